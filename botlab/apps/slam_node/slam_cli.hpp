#pragma once
// The `slam` program's command line: every option of every algorithm, settable on the command
// line or from a --config file (CLI11 INI/TOML: `num-particles = 300`); unknown keys in a config
// file are errors.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "botlab/apps/slam_node/global_localization_cli.hpp"
#include "botlab/apps/slam_node/slam_offline.hpp"
#include "botlab/nodes/slam_node.hpp"

namespace botlab {

// The node options of the slam program: the gyro on (see SlamNodeOptions::use_gyro).
inline SlamNodeOptions with_gyro() {
  SlamNodeOptions o;
  o.use_gyro = true;
  return o;
}

struct SlamProgramOptions {
  std::string log_path;
  std::string lcm_url;
  bool mapping_only = false;
  bool action_only = false;
  std::string localization_map;
  std::string pose_clock = "auto";  // auto | robot | log: the clock of --pose-channel's utime
  std::string convention = "clockwise";
  std::string ray_timing = "auto";       // auto | logged | spread (slam::RayTimingOptions)
  std::string utime_marks = "scan-end";  // scan-end | scan-start (spread timing)
  std::string truth_align = "none";      // none | first-pose | best-fit
  std::vector<double> initial_pose;      // x y theta
  std::vector<double> map_origin;        // x y; default: the map centred on the start
  std::vector<double> lidar_pose;        // x y theta of the lidar in the robot frame
  // The 2017 Sweep logs' rays were measured 0.05 s before their spread times (see the SLAM
  // README: the value of least scan-to-map residual).
  double ray_time_offset_s = -0.05;
  // Initial particle spread; unset: 0, except in localization only (see kLocalization*).
  std::optional<double> initial_x_std_m, initial_y_std_m, initial_theta_std_rad;
  GlobalLocalizationFlags global;
  bool no_particles = false;
  bool quiet = false;
  OfflineOptions offline;
  SlamNodeOptions node = with_gyro();
  slam::SlamOptions slam;
};

// Localization only starts with this spread unless told otherwise: a prior map's frame is never
// exactly where the robot was put (on sweep_drive_square the staff map's frame is ~5 cm from
// the start), and with no spread the filter cannot move there.
constexpr double kLocalizationInitialXyStdM = 0.05;
constexpr double kLocalizationInitialThetaStdRad = 0.03;

// Declares every option on `app`, bound to `options`, with the defaults it holds.
void add_slam_options(CLI::App& app, SlamProgramOptions& options);

// Completes `options` after parsing: the mode, enums from their names, the map placement.
// Throws std::invalid_argument for inconsistent choices.
void resolve_slam_options(SlamProgramOptions& options);

}  // namespace botlab
