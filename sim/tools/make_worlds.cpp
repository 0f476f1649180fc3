// botlab-sim-worlds: the simulator's worlds as BotLab .map files.
//   botlab-sim-worlds --out-dir data/worlds      the project's worlds (sim/lib/project_worlds.cpp)
//   botlab-sim-worlds from-log IN.log -o W.map   a world drawn from a log's LIDAR at TRUE_POSE,
//                                                closed where the lidar never looked (log_world.hpp)
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "botlab/planning/distance_grid.hpp"
#include "botlab/slam/pose_history.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "sim/lib/project_worlds.hpp"
#include "sim/tools/log_world.hpp"

namespace {

struct FromLogArgs {
  std::string log;
  std::string out_map;
  std::string png;
  std::string json;
  std::string lidar_channel = botlab::channels::kLidar;
  std::string truth_channel = botlab::channels::kTruePose;
  int pixels_per_cell = 2;
  double robot_radius_m = 0.1;     // the simulator's footprint, for the start's clearance
  double start_clearance_m = 0.3;  // the start: the first scan pose at least this far from walls
  botlab::sim::LogWorldOptions world;
};

struct LoggedRun {
  std::vector<botlab::slam::LidarScan> scans;
  botlab::slam::PoseHistory truth;
  std::vector<botlab::Pose2> truth_path;
  std::size_t undecodable = 0;
  std::size_t problems = 0;
};

// Every scan and every truth pose of the log (the truth kept whole: no forgetting, no jump repair).
LoggedRun read_run(const FromLogArgs& a) {
  botlab::slam::PoseHistoryOptions history;
  history.repair_jumps = false;
  history.keep_s = 1e9;  // [s]: longer than any log
  history.max_gap_s = 1e9;
  history.max_extrapolation_s = 0.0;
  LoggedRun run{{}, botlab::slam::PoseHistory(history), {}, 0, 0};
  botlab::LogReader reader(a.log);
  while (const std::optional<botlab::LogEvent> event = reader.next()) {
    if (event->channel == a.lidar_channel) {
      const auto msg = botlab::decode_message<lcmtypes::lidar_t>(event->data);
      std::optional<botlab::slam::LidarScan> scan;
      if (msg) scan = botlab::scan_from_message(*msg, botlab::slam::AngleConvention::kClockwise);
      if (!scan || botlab::slam::scan_problem(*scan)) {
        ++run.undecodable;
        continue;
      }
      run.scans.push_back(std::move(*scan));
    } else if (event->channel == a.truth_channel) {
      const auto msg = botlab::decode_message<lcmtypes::pose_xyt_t>(event->data);
      if (!msg) {
        ++run.undecodable;
        continue;
      }
      const botlab::StampedPose2 p = botlab::from_message(*msg);
      run.truth.add(p);
      run.truth_path.push_back(p.pose);
    }
  }
  run.problems = reader.problems().size();
  for (const botlab::LogProblem& p : reader.problems())
    std::cerr << "botlab-sim-worlds: warning: " << a.log << ": " << botlab::describe(p) << "\n";
  if (run.scans.empty()) throw botlab::InputError(a.log, 0, "no lidar_t scans on channel '" + a.lidar_channel + "'");
  if (run.truth.empty())
    throw botlab::InputError(a.log, 0,
                             "no pose_xyt_t poses on channel '" + a.truth_channel + "' to draw the scans from");
  return run;
}

void write_picture(const FromLogArgs& a, const botlab::OccupancyGrid& world, const std::vector<botlab::Pose2>& path) {
  cv::Mat image = botlab::render_grid(world, {a.pixels_per_cell});
  std::vector<cv::Point> points;
  for (const botlab::Pose2& p : path) points.push_back(botlab::world_to_pixel(world, {p.x, p.y}, {a.pixels_per_cell}));
  if (points.size() > 1) cv::polylines(image, points, false, {0, 150, 0}, 1, cv::LINE_AA);
  if (!points.empty()) cv::circle(image, points.front(), 3 * a.pixels_per_cell, {220, 220, 0}, -1, cv::LINE_AA);
  botlab::write_png(image, a.png);
}

// The start of a world drawn from a log: the truth at the first drawn scan whose pose is at
// least start_clearance_m from every wall of the world (a 180-degree scanner never sees behind
// its first pose, which can therefore lie against a closed cell), else the first drawn scan's.
struct LogStart {
  std::optional<botlab::Pose2> pose;
  std::size_t scan = 0;
  double clearance_m = 0.0;  // of `pose` from the walls
};

LogStart choose_start(const LoggedRun& run, const botlab::OccupancyGrid& world, double start_clearance_m) {
  botlab::planning::DistanceGridOptions walls_only;
  walls_only.obstacle_min_log_odds = 1;
  const botlab::planning::DistanceGrid distances(world, walls_only);
  auto clearance_at = [&](const botlab::Pose2& p) {
    const botlab::CellIndex c = world.world_to_cell({p.x, p.y});
    return world.contains(c) ? static_cast<double>(distances.distance_m(c)) : 0.0;
  };
  LogStart start;
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    const std::optional<botlab::Pose2> p = run.truth.at(run.scans[k].utime);
    if (!p) continue;
    if (!start.pose) {
      start.pose = p;
      start.scan = k;
    }
    if (clearance_at(*p) >= start_clearance_m) {
      start.pose = p;
      start.scan = k;
      break;
    }
  }
  if (start.pose) start.clearance_m = clearance_at(*start.pose);
  return start;
}

int from_log(const FromLogArgs& a) {
  const LoggedRun run = read_run(a);
  const auto truth_at = [&](botlab::TimestampUs t) { return run.truth.at(t); };
  const botlab::sim::LogWorld w = botlab::sim::world_from_scans(run.scans, truth_at, a.world);
  const LogStart chosen = choose_start(run, w.world, a.start_clearance_m);
  if (!chosen.pose) throw std::runtime_error(a.log + ": no scan has a truth pose");
  const std::optional<botlab::Pose2>& start = chosen.pose;
  const std::size_t start_scan = chosen.scan;
  const double clearance = chosen.clearance_m;
  botlab::write_map_file(w.world, a.out_map);
  if (!a.png.empty()) write_picture(a, w.world, run.truth_path);

  const botlab::sim::LogWorldStats& s = w.stats;
  nlohmann::json j = {
      {"log", a.log},
      {"map", a.out_map},
      {"cells",
       {{"width", w.world.width()},
        {"height", w.world.height()},
        {"meters_per_cell", w.world.meters_per_cell()},
        {"origin", {w.world.origin().x, w.world.origin().y}}}},
      {"size_m", {w.world.width() * w.world.meters_per_cell(), w.world.height() * w.world.meters_per_cell()}},
      {"free_cells", s.free_cells},
      {"wall_cells_seen", s.wall_cells},
      {"closed_cells", s.closed_cells},
      {"free_area_m2", static_cast<double>(s.free_cells) * w.world.meters_per_cell() * w.world.meters_per_cell()},
      {"scans",
       {{"in_log", run.scans.size()},
        {"drawn", s.scans_drawn},
        {"without_truth", s.scans_without_truth},
        {"undecodable", run.undecodable}}},
      {"rays",
       {{"used", s.rays.used},
        {"hits", s.rays.hits},
        {"no_return", s.rays.no_return},
        {"too_short", s.rays.too_short},
        {"beyond_max", s.rays.beyond_max},
        {"non_finite", s.rays.non_finite}}},
      {"max_range_m", a.world.scan.max_range_m},
      {"start", {start->x, start->y, start->theta}},
      {"start_scan", start_scan},
      {"start_clearance_m", clearance},
      {"start_clear", clearance > a.robot_radius_m}};
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << j.dump(2) << "\n";
    if (!out.flush()) throw std::runtime_error(a.json + ": cannot write");
  }
  std::printf(
      "%s: %d x %d cells (%.1f m x %.1f m), %zu free (%.0f m^2), %zu seen occupied, %zu never observed (walls)\n",
      a.out_map.c_str(), w.world.width(), w.world.height(), w.world.width() * w.world.meters_per_cell(),
      w.world.height() * w.world.meters_per_cell(), s.free_cells, j["free_area_m2"].get<double>(), s.wall_cells,
      s.closed_cells);
  std::printf(
      "scans drawn %zu of %zu (%zu without truth, %zu undecodable); start %.9g,%.9g,%.9g (scan %zu, clearance %.3f "
      "m%s)\n",
      s.scans_drawn, run.scans.size(), s.scans_without_truth, run.undecodable, start->x, start->y, start->theta,
      start_scan, clearance, clearance > a.robot_radius_m ? "" : ": NOT clear for the robot");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"botlab-sim-worlds: write simulator worlds as BotLab .map files"};
  std::string out_dir;
  app.add_option("--out-dir", out_dir, "Write the project's worlds (NAME.map) into this directory")
      ->check(CLI::ExistingDirectory);
  FromLogArgs a;
  CLI::App* cmd =
      app.add_subcommand("from-log", "A world from a log: LIDAR drawn at TRUE_POSE, never-observed cells closed");
  cmd->add_option("log", a.log,
                  "BotLab log with lidar_t scans and pose_xyt_t truth (e.g. from botlab-log import-carmen)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", a.out_map, "The world (.map)")->required();
  cmd->add_option("--png", a.png, "Picture of the world with the logged path (green) and start (cyan)");
  cmd->add_option("--json", a.json, "Report: size, cells, scans, rays, start and its clearance");
  cmd->add_option("--lidar-channel", a.lidar_channel, "lidar_t channel")->capture_default_str();
  cmd->add_option("--truth-channel", a.truth_channel, "pose_xyt_t channel of the true poses")->capture_default_str();
  cmd->add_option("--meters-per-cell", a.world.meters_per_cell, "World resolution [m]")->capture_default_str();
  cmd->add_option("--max-range", a.world.scan.max_range_m, "Longer rays are dropped [m]")->capture_default_str();
  cmd->add_option("--min-range", a.world.scan.min_range_m, "Shorter rays are dropped [m]")->capture_default_str();
  cmd->add_option("--wall-margin-cells", a.world.wall_margin_cells, "Closed cells around the observed box")
      ->capture_default_str();
  cmd->add_option("--pixels-per-cell", a.pixels_per_cell, "PNG scale")->capture_default_str()->check(CLI::Range(1, 16));
  cmd->add_option("--robot-radius", a.robot_radius_m, "Footprint radius for the start's clearance check [m]")
      ->capture_default_str();
  cmd->add_option("--start-clearance", a.start_clearance_m,
                  "The start is the first scan pose at least this far from every wall [m]")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (cmd->parsed()) return from_log(a);
    if (out_dir.empty()) {
      std::fprintf(stderr, "botlab-sim-worlds: error: give --out-dir DIR or the from-log command (see --help)\n");
      return 1;
    }
    for (const auto& world : botlab::sim::project_worlds()) {
      const std::string path = out_dir + "/" + world.name + ".map";
      botlab::write_map_file(world.grid, path);
      std::printf("%s: %s (start %g, %g, %g)\n", path.c_str(), world.description.c_str(), world.start.x, world.start.y,
                  world.start.theta);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "botlab-sim-worlds: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
