#pragma once
// Running the slam program's pipeline (command line -> options -> offline run) inside a test.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "botlab/apps/slam_node/slam_cli.hpp"
#include "botlab/apps/slam_node/slam_offline.hpp"
#include "botlab/common/map_file.hpp"
#include "tests/support/test_paths.hpp"

namespace botlab::test {

inline std::string real_log(const std::string& name) { return botlab_data("logs/" + name + ".log").string(); }
inline std::string real_map(const std::string& name) { return botlab_data("maps/" + name + ".map").string(); }

// Parses `args` as the slam command line would and resolves them (throws on errors).
inline SlamProgramOptions parse_slam_args(std::vector<std::string> args) {
  CLI::App app;
  SlamProgramOptions options;
  add_slam_options(app, options);
  args.insert(args.begin(), "slam");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  options.quiet = true;
  resolve_slam_options(options);
  return options;
}

// Runs slam offline with these arguments; the report is returned.
inline nlohmann::json run_slam(const std::vector<std::string>& args) {
  SlamProgramOptions o = parse_slam_args(args);
  std::optional<OccupancyGrid> prior;
  if (!o.localization_map.empty()) prior = read_map_file(o.localization_map);
  return to_json(run_offline(o.offline, o.node, o.slam, prior).report);
}

// The report's accuracy sections: the truth as logged (its tracked point), at the rotation
// centre aligned at the first pose, and at the rotation centre aligned by the best fit.
constexpr char kAsLogged[] = "accuracy";
constexpr char kCentre[] = "accuracy_truth_at_rotation_centre";
constexpr char kCentreBestFit[] = "accuracy_truth_at_rotation_centre_best_fit";

inline double rms(const nlohmann::json& report, const std::string& clock, const std::string& who,
                  const std::string& section = kAsLogged) {
  return report.at(section).at(clock).at(who).at("rms_distance_m").get<double>();
}
inline double final_error(const nlohmann::json& report, const std::string& clock, const std::string& who,
                          const std::string& section = kAsLogged) {
  return report.at(section).at(clock).at(who).at("final_distance_m").get<double>();
}

}  // namespace botlab::test
