// astar_test: BotLab's A* test harness. Plans every query of every NAME.map / NAME_poses.txt
// problem in a folder, prints pass/fail per problem and planning-time statistics, and exits
// non-zero unless the whole run was clean.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "botlab/common/text_scan.hpp"
#include "botlab/planning/astar_harness.hpp"
#include "botlab/planning/sample_stats.hpp"

namespace {

using botlab::planning::ProblemReport;
using botlab::planning::SampleStats;
using botlab::planning::summarize;

constexpr int kExitClean = 0;
constexpr int kExitNotClean = 1;
constexpr int kExitUsage = 2;

constexpr const char* kDescription = R"(astar_test: the BotLab A* test harness.

Runs every NAME.map in --data-dir that has a NAME_poses.txt beside it (first line N, then N
lines 'start_x start_y goal_x goal_y should_exist'), plans each query with the robot radius,
and prints per problem PASS / FAIL / ERROR, then min / mean / max / median / std of planning
time [us] for successful and for failed plans, per problem and overall (wall-clock time of the
planner call only; the distance grid is built once per map and timed apart).

A query passes when a path is expected and the returned path starts in the start cell, ends in
the goal cell, keeps every waypoint at least the radius from occupied cells (BotLab's rule) and
keeps every segment clear of the radius-inflated obstacles (stricter); or when no path is
expected and none is returned.

A map or poses file that cannot be read or is malformed is reported as ERROR with FILE:LINE and
the problem is skipped (not misparsed); the other problems still run and are reported.

Exit status: 0 when every problem passed; 1 when any query failed or any input file was
malformed (the run was not clean: read the PASS lines for the problems that did run); 2 for
bad arguments or an unreadable --data-dir, or when it holds no problem.
)";

nlohmann::json stats_json(const SampleStats& s) {
  return {{"count", s.count}, {"min_us", s.min},       {"mean_us", s.mean},
          {"max_us", s.max},  {"median_us", s.median}, {"std_us", s.stddev}};
}

nlohmann::json point_json(botlab::Point2 p) { return nlohmann::json::array({p.x, p.y}); }

nlohmann::json problem_json(const ProblemReport& p) {
  nlohmann::json j = {{"name", p.name},
                      {"map_file", p.map_file.string()},
                      {"poses_file", p.poses_file.string()},
                      {"status", p.has_input_error() ? "error" : (p.passed() ? "pass" : "fail")}};
  if (p.has_input_error()) {
    j["error"] = p.input_error;
    return j;
  }
  j["distance_grid_us"] = p.distance_grid_us;
  j["queries_passed"] = p.queries_passed();
  j["queries_total"] = p.queries.size();
  j["timing"] = {{"success", stats_json(summarize(p.success_times_us))},
                 {"failure", stats_json(summarize(p.failure_times_us))}};
  nlohmann::json queries = nlohmann::json::array();
  for (const auto& q : p.queries) {
    nlohmann::json path = nlohmann::json::array();
    for (const auto& w : q.result.waypoints) path.push_back(point_json(w));
    queries.push_back({{"index", q.index},
                       {"line", q.query.line},
                       {"start", point_json(q.query.start)},
                       {"goal", point_json(q.query.goal)},
                       {"should_exist", q.query.path_should_exist},
                       {"status", botlab::planning::to_string(q.result.status)},
                       {"passed", q.verdict.passed},
                       {"reason", q.verdict.reason},
                       {"expansions", q.result.expansions},
                       {"cost_m", q.result.cost_m},
                       {"path", path},
                       {"plan_time", stats_json(summarize(q.plan_times_us))}});
  }
  j["queries"] = queries;
  return j;
}

void print_stats_table(const char* title, const std::vector<ProblemReport>& problems, bool success) {
  std::printf("\n%s [us]\n  %-12s %7s %10s %10s %10s %10s %10s\n", title, "problem", "count", "min", "mean", "max",
              "median", "std");
  std::vector<double> all;
  auto row = [](const std::string& name, const SampleStats& s) {
    if (s.count == 0) {
      std::printf("  %-12s %7zu %10s %10s %10s %10s %10s\n", name.c_str(), s.count, "-", "-", "-", "-", "-");
    } else {
      std::printf("  %-12s %7zu %10.1f %10.1f %10.1f %10.1f %10.1f\n", name.c_str(), s.count, s.min, s.mean, s.max,
                  s.median, s.stddev);
    }
  };
  for (const auto& p : problems) {
    if (p.has_input_error()) continue;
    const auto& times = success ? p.success_times_us : p.failure_times_us;
    all.insert(all.end(), times.begin(), times.end());
    row(p.name, summarize(times));
  }
  row("all", summarize(all));
}

struct CliOptions {
  std::string data_dir;
  double robot_radius_m = 0.1;
  int repeats = 1;
  std::string json_path;
  std::string paths_path;
  bool verbose = false;
};

// The command line; an exit code when the program should stop (help, or bad arguments).
std::optional<int> parse_command_line(int argc, char** argv, CliOptions& o) {
  CLI::App app{kDescription, "astar_test"};
  app.add_option("--data-dir", o.data_dir, "Folder of NAME.map + NAME_poses.txt problems")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--robot-radius", o.robot_radius_m, "Robot radius [m] for planning and judging")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--repeats", o.repeats, "Plans per query (all timed, the last judged)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--json", o.json_path, "Write a JSON report (per problem and per query)");
  app.add_option("--paths-out", o.paths_path,
                 "Write one line per query: NAME INDEX then the path's x y pairs [m] "
                 "(nothing after INDEX when no path)");
  app.add_flag("-v,--verbose", o.verbose, "Print every query, not only the failed ones");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitClean : kExitUsage;
  }
  return std::nullopt;
}

// Problems and queries passed, over the run.
struct RunTotals {
  std::size_t passed = 0, failed = 0, errors = 0, queries = 0, queries_passed = 0;
  bool clean() const { return failed == 0 && errors == 0; }
};

// A problem's line (PASS / FAIL / ERROR) and its failed queries (every query when verbose).
void print_problem(const ProblemReport& p, bool verbose) {
  if (p.has_input_error()) {
    std::printf("ERROR %-10s %s\n", p.name.c_str(), p.input_error.c_str());
    return;
  }
  std::printf("%s  %-10s %zu/%zu queries passed (distance grid %.0f us)\n", p.passed() ? "PASS" : "FAIL",
              p.name.c_str(), p.queries_passed(), p.queries.size(), p.distance_grid_us);
  for (const auto& q : p.queries) {
    if (q.verdict.passed && !verbose) continue;
    std::printf("      %s query %d (%s:%d) (%g, %g) -> (%g, %g), path %sexpected: %s\n",
                q.verdict.passed ? "ok  " : "FAIL", q.index, p.poses_file.filename().c_str(), q.query.line,
                q.query.start.x, q.query.start.y, q.query.goal.x, q.query.goal.y,
                q.query.path_should_exist ? "" : "not ", q.verdict.reason.c_str());
  }
}

// Runs every problem, printing each as it finishes.
std::vector<ProblemReport> run_problems(const CliOptions& cli, const std::vector<std::string>& names,
                                        RunTotals& totals) {
  botlab::planning::HarnessOptions options;
  options.astar.robot_radius_m = cli.robot_radius_m;
  options.repeats = cli.repeats;
  std::vector<ProblemReport> problems;
  for (const auto& name : names) {
    ProblemReport p = botlab::planning::run_problem(cli.data_dir, name, options);
    if (p.has_input_error()) {
      ++totals.errors;
    } else {
      (p.passed() ? totals.passed : totals.failed) += 1;
      totals.queries += p.queries.size();
      totals.queries_passed += p.queries_passed();
    }
    print_problem(p, cli.verbose);
    problems.push_back(std::move(p));
  }
  return problems;
}

void write_json(const CliOptions& cli, const RunTotals& t, const std::vector<ProblemReport>& problems) {
  nlohmann::json j = {{"data_dir", cli.data_dir}, {"robot_radius_m", cli.robot_radius_m}, {"repeats", cli.repeats},
                      {"clean", t.clean()},       {"problems_passed", t.passed},          {"problems_failed", t.failed},
                      {"input_errors", t.errors}, {"queries_passed", t.queries_passed},   {"queries_total", t.queries}};
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> all_success, all_failure;
  for (const auto& p : problems) {
    list.push_back(problem_json(p));
    all_success.insert(all_success.end(), p.success_times_us.begin(), p.success_times_us.end());
    all_failure.insert(all_failure.end(), p.failure_times_us.begin(), p.failure_times_us.end());
  }
  j["timing"] = {{"success", stats_json(summarize(all_success))}, {"failure", stats_json(summarize(all_failure))}};
  j["problems"] = list;
  std::ofstream out(cli.json_path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(cli.json_path + ": write failed");
}

void write_paths(const std::string& path, const std::vector<ProblemReport>& problems) {
  std::ofstream out(path);
  for (const auto& p : problems) {
    for (const auto& q : p.queries) {
      out << p.name << ' ' << q.index;
      for (const auto& w : q.result.waypoints) {
        out << ' ' << botlab::format_shortest(w.x) << ' ' << botlab::format_shortest(w.y);
      }
      out << '\n';
    }
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

int main(int argc, char** argv) {
  CliOptions cli;
  if (const std::optional<int> exit_code = parse_command_line(argc, argv, cli)) return *exit_code;
  std::vector<std::string> names;
  try {
    names = botlab::planning::find_problems(cli.data_dir);
  } catch (const std::exception& e) {
    std::cerr << "astar_test: error: " << e.what() << "\n";
    return kExitUsage;
  }
  if (names.empty()) {
    std::cerr << "astar_test: error: no NAME.map with NAME_poses.txt in " << cli.data_dir << "\n";
    return kExitUsage;
  }

  std::printf("astar_test: %s (robot radius %.3f m, %d plan%s per query)\n", cli.data_dir.c_str(), cli.robot_radius_m,
              cli.repeats, cli.repeats == 1 ? "" : "s");
  RunTotals totals;
  const std::vector<ProblemReport> problems = run_problems(cli, names, totals);
  print_stats_table("Planning time, successful plans", problems, true);
  print_stats_table("Planning time, failed plans", problems, false);
  std::printf("\n%s: %zu of %zu problems passed, %zu failed, %zu input error%s; %zu of %zu queries passed\n",
              totals.clean() ? "CLEAN" : "NOT CLEAN", totals.passed, problems.size(), totals.failed, totals.errors,
              totals.errors == 1 ? "" : "s", totals.queries_passed, totals.queries);
  try {
    if (!cli.json_path.empty()) write_json(cli, totals, problems);
    if (!cli.paths_path.empty()) write_paths(cli.paths_path, problems);
  } catch (const std::exception& e) {
    std::cerr << "astar_test: error: " << e.what() << "\n";
    return kExitUsage;
  }
  return totals.clean() ? kExitClean : kExitNotClean;
}
