// botlab-log: inspect, export, cut and extract maps from LCM log files.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>
#include <utility>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/logtools/carmen/carmen_import.hpp"
#include "botlab/foxglove/mcap_export.hpp"
#include "botlab/logtools/csv_export.hpp"
#include "botlab/logtools/log_cut.hpp"
#include "botlab/logtools/log_map.hpp"
#include "botlab/logtools/log_summary.hpp"
#include "botlab/apps/slam_node/pose_log_rms.hpp"
#include "botlab/messages/channels.hpp"

namespace {

void warn_problems(const std::vector<botlab::LogProblem>& problems) {
  for (const auto& p : problems) std::cerr << "warning: " << botlab::describe(p) << "\n";
}

std::set<std::string> split_list(const std::string& csv) {
  std::set<std::string> out;
  std::stringstream ss(csv);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.insert(item);
  }
  return out;
}

// "A,B" as two numbers, for options such as --odometry-noise TRANS,ROT.
std::pair<double, double> parse_number_pair(const std::string& text, const std::string& option,
                                            const std::string& form) {
  const std::size_t comma = text.find(',');
  double a = 0.0, b = 0.0;
  std::size_t used_a = 0, used_b = 0;
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    const std::string first = text.substr(0, comma), second = text.substr(comma + 1);
    a = std::stod(first, &used_a);
    b = std::stod(second, &used_b);
    if (used_a != first.size() || used_b != second.size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw std::invalid_argument(option + ": expected " + form + " (two numbers separated by a comma), got '" + text +
                                "'");
  }
  return {a, b};
}

struct CarmenCommand {
  std::string input, output;
  std::string noise = "0.05,0.05";
  std::string cross_noise = "0,0";
  std::string odometry = "auto", no_return = "auto", clock = "ipc", laser = "auto", pose = "laser";
  bool json = false;
  std::size_t max_warnings = 20;
  botlab::carmen::CarmenImportOptions options;
};

CLI::App* add_carmen_subcommand(CLI::App& app, CarmenCommand& c) {
  auto* cmd =
      app.add_subcommand("import-carmen",
                         "Convert a CARMEN text log (plain or gzip; e.g. the Radish data sets) into a BotLab log: "
                         "LIDAR, TRUE_POSE, ODOMETRY");
  cmd->add_option("log", c.input, "CARMEN log (.log or .log.gz)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", c.output, "Output LCM log")->required();
  cmd->add_option("--odometry-noise", c.noise,
                  "Synthesized odometry: standard deviations TRANS,ROT per metre driven and per radian turned "
                  "(Probabilistic Robotics table 5.6)")
      ->capture_default_str();
  cmd->add_option("--odometry-cross-noise", c.cross_noise,
                  "Synthesized odometry: ROT_PER_M,TRANS_PER_RAD: heading noise per metre driven [rad/m], "
                  "translation noise per radian turned [m/rad]")
      ->capture_default_str();
  cmd->add_option("--min-trans-for-heading", c.options.noise.min_trans_for_heading_m,
                  "Synthesized odometry: a move shorter than this [m] is a pure rotation")
      ->capture_default_str();
  cmd->add_option("--seed", c.options.seed, "Synthesized odometry's random seed")->capture_default_str();
  cmd->add_option("--max-scans", c.options.max_scans, "Convert only the first K scans (0: all)")->capture_default_str();
  cmd->add_option("--odometry", c.odometry,
                  "ODOMETRY source: auto (the log's ODOM lines when they are a time series, else synthesized), "
                  "synthesized, logged")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "synthesized", "logged"}));
  cmd->add_option("--no-return", c.no_return,
                  "Readings written as no return (0): auto (>= 80 m or the log's saturation value), none, or a "
                  "range in metres (readings >= it)")
      ->capture_default_str();
  cmd->add_option("--clock", c.clock, "CARMEN timestamp to use: ipc (the message's) or logger")
      ->capture_default_str()
      ->check(CLI::IsMember({"ipc", "logger"}));
  cmd->add_option("--laser", c.laser,
                  "Laser message: auto (ROBOTLASER1 when present, else FLASER), flaser, robotlaser1")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "flaser", "robotlaser1"}));
  cmd->add_option("--pose", c.pose,
                  "TRUE_POSE and ODOMETRY describe the laser (default: what SLAM with the lidar at the robot origin "
                  "estimates) or the robot (then run slam --lidar-pose with the printed offset)")
      ->capture_default_str()
      ->check(CLI::IsMember({"laser", "robot"}));
  cmd->add_flag("--strict", c.options.strict, "Stop at the first problem in the input instead of skipping the line");
  cmd->add_flag("--json", c.json, "Print the summary as JSON");
  cmd->add_option("--max-warnings", c.max_warnings, "Print at most this many problems (all are in --json)")
      ->capture_default_str();
  return cmd;
}

void run_carmen_command(CarmenCommand& c) {
  using Options = botlab::carmen::CarmenImportOptions;
  Options& o = c.options;
  std::tie(o.noise.trans_std_per_m, o.noise.rot_std_per_rad) =
      parse_number_pair(c.noise, "--odometry-noise", "TRANS,ROT");
  std::tie(o.noise.rot_std_per_m, o.noise.trans_std_per_rad) =
      parse_number_pair(c.cross_noise, "--odometry-cross-noise", "ROT_PER_M,TRANS_PER_RAD");
  o.odometry = c.odometry == "logged"        ? Options::OdometrySource::kLogged
               : c.odometry == "synthesized" ? Options::OdometrySource::kSynthesized
                                             : Options::OdometrySource::kAuto;
  if (c.no_return == "auto") {
    o.no_return = Options::NoReturn::kAuto;
  } else if (c.no_return == "none") {
    o.no_return = Options::NoReturn::kNone;
  } else {
    std::size_t used = 0;
    try {
      o.no_return_range_m = std::stod(c.no_return, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != c.no_return.size()) {
      throw std::invalid_argument("--no-return: expected auto, none or a range in metres, got '" + c.no_return + "'");
    }
    o.no_return = Options::NoReturn::kFixed;
  }
  o.clock = c.clock == "logger" ? Options::Clock::kLogger : Options::Clock::kIpc;
  o.laser = c.laser == "flaser"        ? Options::LaserMessage::kFlaser
            : c.laser == "robotlaser1" ? Options::LaserMessage::kRobotLaser1
                                       : Options::LaserMessage::kAuto;
  o.pose = c.pose == "robot" ? Options::PoseReference::kRobot : Options::PoseReference::kLaser;
  const auto result = botlab::carmen::import_carmen_log(c.input, c.output, o);
  std::cerr << botlab::carmen::format_import_warnings(result.summary, c.max_warnings);
  if (c.json) {
    std::cout << botlab::carmen::to_json(result).dump(2) << "\n";
  } else {
    std::cout << botlab::carmen::format_import_summary(result);
  }
}

std::string strip_log_suffix(const std::string& path) {
  const std::string name = path.substr(path.find_last_of('/') + 1);
  return name.size() > 4 && name.compare(name.size() - 4, 4, ".log") == 0 ? name.substr(0, name.size() - 4) : name;
}

// `info`, `export`, `map` and `cut`: each subcommand's options (CarmenCommand and
// botlab::RmsCommand hold their own).
struct InfoCommand {
  std::string log_path;
  bool as_json = false;
};

struct ExportCommand {
  std::string log_path, channel, csv_path;
  botlab::McapExportOptions mcap;
};

struct MapCommand {
  std::string log_path;
  std::string channel = botlab::channels::kSlamMap, out_prefix;
  std::optional<double> at_s;
  int pixels_per_cell = 2;
};

struct CutCommand {
  std::string log_path;
  botlab::CutOptions options;
  std::string out_log, include_list, exclude_list;
};

CLI::App* add_info_subcommand(CLI::App& app, InfoCommand& c) {
  auto* info = app.add_subcommand("info", "Per channel: type (by fingerprint), count, rate, span, clock offset");
  info->add_option("log", c.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", c.as_json, "Print JSON instead of a table");
  return info;
}

CLI::App* add_export_subcommand(CLI::App& app, ExportCommand& c) {
  auto* exp = app.add_subcommand("export",
                                 "Write one channel as CSV (poses, odometry, encoders, IMU, motor commands, "
                                 "lidar, paths, particles), or every channel as MCAP for Foxglove");
  exp->add_option("log", c.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  auto* channel_option = exp->add_option("--channel", c.channel, "Channel to export (CSV)");
  auto* csv_option = exp->add_option("--csv", c.csv_path, "Output CSV file ('-' for standard output)");
  auto* mcap_option = exp->add_option(
      "--mcap", c.mcap.mcap_path, "Output MCAP file: every channel, Foxglove's schemas (botlab/foxglove/README.md)");
  mcap_option->excludes(channel_option)->excludes(csv_option);
  exp->add_option("--lidar-convention", c.mcap.lidar_convention,
                  "MCAP: the lidar's angle direction (BotLab's: clockwise; a current MBot's: counterclockwise)")
      ->check(CLI::IsMember({"clockwise", "counterclockwise"}))
      ->capture_default_str()
      ->needs(mcap_option);
  exp->add_option("--report", c.mcap.report_path, "MCAP: write the summary as JSON here")->needs(mcap_option);
  return exp;
}

CLI::App* add_map_subcommand(CLI::App& app, MapCommand& c) {
  auto* map = app.add_subcommand("map", "Write the last map on a channel (or the one at --at) as .map and .png");
  map->add_option("log", c.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  map->add_option("--channel", c.channel, "Map channel")->capture_default_str();
  map->add_option("--at", c.at_s, "Seconds after the log's first event: take the last map published by then");
  map->add_option("-o,--out", c.out_prefix,
                  "Output prefix: writes PREFIX.map and PREFIX.png (default: the log's name)");
  map->add_option("--pixels-per-cell", c.pixels_per_cell, "PNG scale")->capture_default_str()->check(CLI::Range(1, 16));
  return map;
}

CLI::App* add_cut_subcommand(CLI::App& app, CutCommand& c) {
  auto* cut = app.add_subcommand("cut", "Copy a time window and a channel selection into a new log");
  cut->add_option("log", c.log_path, "LCM log file")->required()->check(CLI::ExistingFile);
  cut->add_option("--from", c.options.from_s, "Start, seconds after the first event (inclusive)");
  cut->add_option("--to", c.options.to_s, "End, seconds after the first event (inclusive)");
  cut->add_option("--channels", c.include_list, "Comma-separated channels to keep (default: all)");
  cut->add_option("--exclude", c.exclude_list, "Comma-separated channels to drop");
  cut->add_option("-o,--out", c.out_log, "Output log file")->required();
  return cut;
}

void run_info_command(const InfoCommand& c) {
  const auto summary = botlab::summarize_log(c.log_path);
  if (c.as_json) {
    std::cout << botlab::to_json(summary).dump(2) << "\n";
  } else {
    std::cout << botlab::format_summary(summary);
  }
}

// Returns the exit status: 1 when the MCAP exporter failed.
int run_mcap_export(ExportCommand& c) {
  c.mcap.log_path = c.log_path;
  const botlab::McapExportResult result = botlab::export_mcap(c.mcap);
  warn_problems(result.problems);
  if (result.exit_code != 0) {
    std::cerr << "error: the MCAP exporter failed (exit " << result.exit_code << ")\n";
    return 1;
  }
  return 0;
}

void run_csv_export(const ExportCommand& c) {
  if (c.channel.empty() || c.csv_path.empty())
    throw std::invalid_argument("export: give --channel and --csv, or --mcap");
  botlab::CsvExportResult result;
  if (c.csv_path == "-") {
    result = botlab::export_channel_csv(c.log_path, c.channel, std::cout);
  } else {
    std::ofstream out(c.csv_path);
    if (!out) throw std::runtime_error(c.csv_path + ": cannot open for writing");
    result = botlab::export_channel_csv(c.log_path, c.channel, out);
    if (!out.flush()) throw std::runtime_error(c.csv_path + ": write failed");
  }
  warn_problems(result.problems);
  if (result.skipped)
    std::cerr << "warning: " << result.skipped << " events did not decode as " << result.type << " and were skipped\n";
  std::cerr << "exported " << result.messages - result.skipped << " " << result.type << " messages (" << result.rows
            << " rows) from " << c.channel << (c.csv_path == "-" ? "" : " to " + c.csv_path) << "\n";
}

void run_map_command(MapCommand& c) {
  const auto logged = botlab::extract_map(c.log_path, c.channel, c.at_s);
  warn_problems(logged.problems);
  if (c.out_prefix.empty()) c.out_prefix = strip_log_suffix(c.log_path);
  botlab::write_map_file(logged.grid, c.out_prefix + ".map");
  botlab::write_png(botlab::render_grid(logged.grid, {c.pixels_per_cell}), c.out_prefix + ".png");
  std::printf("map %d of %llu on %s at %.3f s (%d x %d cells, %.3f m/cell) -> %s.map, %s.png\n",
              static_cast<int>(logged.index), static_cast<unsigned long long>(logged.maps_on_channel),
              c.channel.c_str(), logged.seconds_from_start, logged.grid.width(), logged.grid.height(),
              logged.grid.meters_per_cell(), c.out_prefix.c_str(), c.out_prefix.c_str());
  if (logged.maps_rejected)
    std::cerr << "warning: " << logged.maps_rejected << " maps did not decode and were skipped\n";
}

void run_cut_command(CutCommand& c) {
  c.options.include = split_list(c.include_list);
  c.options.exclude = split_list(c.exclude_list);
  const auto result = botlab::cut_log(c.log_path, c.out_log, c.options);
  warn_problems(result.problems);
  std::printf("wrote %llu of %llu events to %s\n", static_cast<unsigned long long>(result.events_written),
              static_cast<unsigned long long>(result.events_read), c.out_log.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"botlab-log: inspect and convert BotLab LCM log files"};
  app.require_subcommand(1);
  InfoCommand info_command;
  auto* info = add_info_subcommand(app, info_command);
  ExportCommand export_command;
  auto* exp = add_export_subcommand(app, export_command);
  MapCommand map_command;
  auto* map = add_map_subcommand(app, map_command);
  CutCommand cut_command;
  auto* cut = add_cut_subcommand(app, cut_command);
  botlab::RmsCommand rms_command;
  auto* rms = botlab::add_rms_subcommand(app, rms_command);
  CarmenCommand carmen_command;
  auto* import_carmen = add_carmen_subcommand(app, carmen_command);
  CLI11_PARSE(app, argc, argv);

  try {
    if (*info) {
      run_info_command(info_command);
    } else if (*exp && !export_command.mcap.mcap_path.empty()) {
      return run_mcap_export(export_command);
    } else if (*exp) {
      run_csv_export(export_command);
    } else if (*map) {
      run_map_command(map_command);
    } else if (*import_carmen) {
      run_carmen_command(carmen_command);
    } else if (*rms) {
      botlab::run_rms_command(rms_command, std::cout, std::cerr);
    } else if (*cut) {
      run_cut_command(cut_command);
    }
  } catch (const std::exception& e) {
    std::cerr << "botlab-log: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
