#pragma once
// botlab-sim's command line and config file: one CLI11 option per setting, each bound to its
// field in the component options structs (whose defaults are the defaults shown by --help).
// The same names are the keys of a --config file (TOML/INI); an unknown key is an error.
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "botlab/control/rtr_controller.hpp"
#include "sim/lib/scripts.hpp"
#include "sim/lib/simulation.hpp"

namespace botlab::sim {

struct CliSettings {
  std::string world_path;
  std::vector<double> start;  // x, y, theta when given
  double duration_s = 0.0;
  std::string out_path;
  std::string lcm_url;
  // Command source: exactly one of these, or none with --lcm-url (commands from the LCM).
  std::string cmd_log_path;
  double rtr_square_side_m = 0.0;     // > 0: RTR controller around a square (rtr_source.hpp)
  std::string rtr_waypoints_path;     // RTR controller along the waypoints of this file
  int rtr_laps = 1;                   // laps of --rtr-square
  std::string rtr_pose = "odometry";  // the pose the RTR controller uses: odometry or true
  RtrOptions rtr;
  std::string script;            // "square"
  std::vector<double> constant;  // v, w
  SquareScriptOptions square;
  double command_rate_hz = 20.0;  // scripted commands (square and constant)
  double real_time_factor = 0.0;  // 0 = as fast as possible
  bool real_time_factor_given = false;
  bool quiet = false;
  std::string noise_preset = "realistic";  // NoisePreset, applied by finish()

  SimOptions sim;
  // Settings whose command-line form differs from their field, converted by finish().
  std::vector<double> left_motor_fit;
  std::vector<double> right_motor_fit;
  std::vector<std::string> slip_events;
  double command_timeout_s = 0.0;
  std::string wheel_mode = "ff-pd";
  bool no_lidar = false;
};

// Declares every option on `app`, bound to `settings` (whose current values are the defaults).
void add_options(CLI::App& app, CliSettings& settings);

// After parsing `app`: converts the settings that need it into settings.sim. Throws
// std::invalid_argument with a message naming the option for values it cannot convert.
void finish(const CLI::App& app, CliSettings& settings);

}  // namespace botlab::sim
