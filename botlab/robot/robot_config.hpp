#pragma once
// The robot's configuration (`botlab robot --config robot.toml`): which programs run, on which
// devices and LCM URL, with which options, and how they are supervised. TOML, read with
// toml++; reading is strict: a key this file does not define, a value of the wrong type or out of
// range is an InputError "FILE:LINE: ..." naming the key. A sample with every key:
// data/robot/robot.toml.
//
// Top level:
//   lcm_url = "udpm://239.255.76.67:7667?ttl=0"   every program's --lcm-url
//   log_dir = "robot-logs"                         each program's output goes to LOG_DIR/NAME.log
//   [supervisor]  status_period_s, max_restarts, restart_delay_s, restart_delay_max_s,
//                 stable_after_s, startup_grace_s, stop_timeout_s (RestartPolicy, below)
//   [bridge]             enabled, program, device, baud, options
//   [lidar]              enabled, program, device, baud, mode, options
//   [slam]               enabled, program, options
//   [motion_controller]  enabled, program, options
//   [exploration]        enabled, program, options
//   [logger]             enabled, program, file, options      (lcm-logger)
//   [compat]             enabled, program, options            (mbot_compat; off by default: on
//                        for a stock current MBot, data/robot/mbot.toml)
// `options` is a table of the program's own long options: `num-particles = 300` becomes
// `--num-particles 300`, a flag `quiet = true` `--quiet` (`false`:
// `--no-quiet`), an array `initial-pose = [0, 0, 0]` `--initial-pose 0 0 0`; an option that takes
// true/false as its value is written as a string (`gyro = "false"`: `--gyro false`). The program
// itself checks them when it starts (a program that fails at start stops the bring-up with its
// own message).
#include <string>
#include <vector>

#include "botlab/robot/restart_policy.hpp"

namespace botlab::robot {

// One of the robot's programs as configured. `program` is the executable: a bare name is looked
// up beside `botlab` (the build's program directories), then on PATH.
struct ProgramConfig {
  std::string name;  // the config section: bridge, lidar, slam, motion_controller, exploration, logger, compat
  bool enabled = true;
  std::string program;
  std::string device;                // bridge, lidar: the serial device
  int baud = 0;                      // bridge, lidar
  std::string mode;                  // lidar: standard or express
  std::string file;                  // logger: the LCM log it writes
  std::vector<std::string> options;  // already as command-line words
};

struct RobotConfig {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";  // LCM's default group, kept on this host
  std::string log_dir = "robot-logs";
  double status_period_s = 1.0;  // > 0
  RestartPolicy restart;
  // In start order: logger (to record everything), compat, bridge, lidar, slam,
  // motion_controller, exploration. Stopping goes in reverse.
  std::vector<ProgramConfig> programs;

  const ProgramConfig& program(const std::string& name) const;  // throws std::out_of_range
  ProgramConfig& program(const std::string& name);
  void check() const;  // throws std::invalid_argument naming the field
};

// The configuration with nothing read: every section's defaults (bridge on /dev/mbot_lcm at
// 921600, lidar on /dev/rplidar at 115200 standard, slam and motion_controller on; exploration,
// logger and compat off).
RobotConfig default_robot_config();

// Throws InputError "SOURCE:LINE: message" (a TOML syntax error, an unknown key, a wrong type).
RobotConfig parse_robot_config(const std::string& text, const std::string& source_name);
RobotConfig read_robot_config(const std::string& path);

// The command line of one enabled program (argv[0] = its executable as configured), with the
// devices, URL and options of the configuration.
std::vector<std::string> program_command(const RobotConfig& config, const ProgramConfig& program);

}  // namespace botlab::robot
