#include "sim/app/cli_options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "botlab/common/text_scan.hpp"
#include "sim/lib/noise_presets.hpp"

namespace botlab::sim {
namespace {

WheelMotorFit fit_from(const std::vector<double>& v, const char* option) {
  if (v.size() != 4) {
    throw std::invalid_argument(std::string(option) +
                                " needs 4 numbers: forward slope, forward intercept, backward "
                                "slope, backward intercept");
  }
  return {v[0], v[1], v[2], v[3]};
}

SlipEvent slip_event_from(const std::string& text) {
  std::vector<double> values;
  std::string token;
  std::istringstream in(text);
  while (std::getline(in, token, ',')) {
    double value = 0.0;
    if (!parse_double(token, value)) {
      throw std::invalid_argument("--slip-event '" + text + "': '" + token + "' is not a number");
    }
    values.push_back(value);
  }
  if (values.size() != 4) {
    throw std::invalid_argument("--slip-event '" + text + "' needs 4 numbers: start_s,duration_s,left,right");
  }
  return {values[0], values[1], values[2], values[3]};
}

// The world, the run's length and seed, and where its messages go.
void add_run_options(CLI::App& app, CliSettings& s) {
  app.add_option("--world", s.world_path, "World: a BotLab .map (log-odds > 0 are walls)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--start", s.start, "Start pose x,y,theta [m, m, rad] (default 0,0,0)")->delimiter(',')->expected(3);
  app.add_option("--duration", s.duration_s, "Simulated time to run [s]")->required()->check(CLI::PositiveNumber);
  app.add_option("--seed", s.sim.seed, "Seed of every noise source");
  app.add_option("--out", s.out_path, "Write an LCM log (timestamps = simulated time)");
  app.add_option("--lcm-url", s.lcm_url,
                 "Publish live on this LCM (e.g. udpm://239.255.76.67:7667?ttl=0); without "
                 "another command source, take MBOT_MOTOR_COMMAND from it");
}

// Where the motor commands come from (one source at most) and the scripted sources' settings.
void add_command_options(CLI::App& app, CliSettings& s) {
  auto* cmd_log = app.add_option("--cmd-log", s.cmd_log_path,
                                 "Replay the MBOT_MOTOR_COMMAND messages of this log, timed "
                                 "from its first event")
                      ->check(CLI::ExistingFile);
  auto* script = app.add_option("--script", s.script, "Built-in command script")->check(CLI::IsMember({"square"}));
  auto* constant = app.add_option("--constant", s.constant, "Constant command v,w [m/s, rad/s] for the whole run")
                       ->delimiter(',')
                       ->expected(2);
  auto* rtr_square = app.add_option("--rtr-square", s.rtr_square_side_m,
                                    "Closed loop: the RTR controller drives a counter-clockwise "
                                    "square of this side [m] from the start pose, --laps times")
                         ->check(CLI::PositiveNumber);
  auto* rtr_waypoints = app.add_option("--rtr-waypoints", s.rtr_waypoints_path,
                                       "Closed loop: the RTR controller follows the waypoints of this file, one "
                                       "'x y theta' [m m rad] per line, in the start pose's frame ('#' comments)")
                            ->check(CLI::ExistingFile);
  app.add_option("--laps", s.rtr_laps, "Laps of --rtr-square")->check(CLI::PositiveNumber);
  app.add_option("--rtr-pose", s.rtr_pose,
                 "Pose the RTR controller follows: odometry (the firmware's ODOMETRY, dead "
                 "reckoning) or true (TRUE_POSE in the start frame)")
      ->check(CLI::IsMember({"odometry", "true"}));
  app.add_option("--rtr-kw", s.rtr.kw, "RTR turn gain [rad/s per rad]");
  app.add_option("--rtr-kd", s.rtr.kd, "RTR drive gain [m/s per m]");
  app.add_option("--rtr-max-v-mps", s.rtr.limits.max_v_mps, "RTR speed limit [m/s]");
  app.add_option("--rtr-max-w-radps", s.rtr.limits.max_w_radps, "RTR turn rate limit [rad/s]");
  for (CLI::Option* a : {cmd_log, script, constant, rtr_square, rtr_waypoints}) {
    for (CLI::Option* b : {cmd_log, script, constant, rtr_square, rtr_waypoints}) {
      if (a != b) a->excludes(b);
    }
  }
  app.add_option("--command-rate-hz", s.command_rate_hz, "Publishing rate of scripted commands")
      ->check(CLI::PositiveNumber);
  app.add_option("--square-side-m", s.square.side_m, "Side of --script square [m]");
  app.add_option("--square-laps", s.square.laps, "Laps of --script square");
}

// Wall-clock pacing, output and the noise preset.
void add_pacing_and_noise_options(CLI::App& app, CliSettings& s) {
  app.add_option("--real-time-factor", s.real_time_factor,
                 "Pace simulated time at this multiple of wall time; 0 = as fast as possible "
                 "(0 unless given, or 1 when commands come from a live LCM)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", s.quiet, "No progress or summary lines");
  app.add_option("--noise", s.noise_preset,
                 "Noise preset: realistic (tyre radius, track width and slip errors, sensor "
                 "noise; sim/lib/noise_presets.hpp) or ideal (none). Options given explicitly "
                 "override the preset")
      ->check(CLI::IsMember({"ideal", "realistic"}));
}

// The true robot's geometry and rates.
void add_robot_group(CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  auto* robot = app.add_option_group("Robot", "The true robot (defaults: MBot Classic)");
  robot->add_option("--left-wheel-radius-m", o.robot.left_wheel_radius_m, "True tyre radius");
  robot->add_option("--right-wheel-radius-m", o.robot.right_wheel_radius_m, "True tyre radius");
  robot->add_option("--track-width-m", o.robot.track_width_m, "True effective track width");
  robot->add_option("--footprint-radius-m", o.robot.footprint_radius_m, "Collision circle");
  robot->add_option("--physics-rate-hz", o.physics_rate_hz, "Largest physics step = 1 / this");
  robot->add_option("--true-pose-rate-hz", o.true_pose_rate_hz, "TRUE_POSE rate");
}

// The motor model.
void add_motor_group(CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  auto* motors = app.add_option_group("Motors", "Duty -> wheel speed (motor_model.hpp)");
  motors->add_option("--motor-time-constant-s", o.motors.time_constant_s);
  motors->add_option("--motor-noise-fraction", o.motors.noise_fraction, "Speed noise std / steady-state speed");
  motors->add_option("--battery-voltage-v", o.motors.battery_voltage_v);
  motors->add_option("--nominal-voltage-v", o.motors.nominal_voltage_v, "Voltage the motor fits hold at");
  motors
      ->add_option("--left-motor-fit", s.left_motor_fit,
                   "fwd_slope,fwd_intercept,bwd_slope,bwd_intercept [m/s per duty, m/s] "
                   "(default: the report's fit)")
      ->delimiter(',')
      ->expected(4);
  motors->add_option("--right-motor-fit", s.right_motor_fit, "As --left-motor-fit")->delimiter(',')->expected(4);
}

// Wheel slip.
void add_slip_group(CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  auto* slip = app.add_option_group("Slip", "Wheel slip (robot_body.hpp)");
  slip->add_option("--left-slip", o.slip.left_fraction, "Constant slip fraction");
  slip->add_option("--right-slip", o.slip.right_fraction, "Constant slip fraction");
  slip->add_option("--slip-event", s.slip_events,
                   "start_s,duration_s,left,right: extra slip fractions for a while (repeatable)");
  slip->add_option("--slip-noise-std", o.slip.noise_std, "Random slip fraction std");
  slip->add_option("--slip-noise-std-per-mps2", o.slip.noise_std_per_mps2, "Extra std per m/s^2 of wheel acceleration");
  slip->add_option("--slip-noise-std-per-radps", o.slip.noise_std_per_radps, "Extra std per rad/s of turn rate");
  slip->add_option("--slip-noise-correlation-s", o.slip.noise_correlation_s, "Correlation time of the random slip [s]");
}

// Encoders, IMU and lidar.
void add_sensor_group(CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  auto* sensors = app.add_option_group("Sensors", "Encoders, IMU, lidar");
  sensors->add_option("--gear-ratio", o.encoders.gear_ratio);
  sensors->add_option("--encoder-counts-per-motor-rev", o.encoders.counts_per_motor_rev);
  sensors->add_option("--gyro-noise-density", o.imu.gyro_noise_density_radps_per_sqrthz, "[rad/s/sqrt(Hz)]");
  sensors->add_option("--gyro-bias-radps", o.imu.gyro_bias_radps, "Mean gyro bias");
  sensors->add_option("--gyro-bias-std-radps", o.imu.gyro_bias_std_radps, "Spread of the per-run gyro bias");
  sensors->add_flag("--no-lidar", s.no_lidar, "No lidar (no LIDAR channel)");
  sensors->add_option("--lidar-rays", o.lidar.rays_per_scan, "Rays per scan");
  sensors->add_option("--lidar-rate-hz", o.lidar.scan_rate_hz, "Scans per second");
  sensors->add_option("--lidar-min-range-m", o.lidar.min_range_m);
  sensors->add_option("--lidar-max-range-m", o.lidar.max_range_m);
  sensors->add_option("--lidar-noise-m", o.lidar.range_noise_std_m, "Range noise std");
  sensors->add_option("--lidar-dropout", o.lidar.dropout_probability, "Per-ray probability");
}

// The firmware's control loop.
void add_firmware_group(CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  auto* firmware = app.add_option_group("Firmware", "The control loop (firmware_sil.hpp)");
  firmware->add_option("--firmware-rate-hz", o.firmware.loop_rate_hz, "Control loop rate");
  firmware->add_option("--max-wheel-speed-mps", o.firmware.drive.max_wheel_mps);
  s.command_timeout_s = static_cast<double>(o.firmware.drive.command_timeout_us) * 1e-6;
  firmware->add_option("--command-timeout-s", s.command_timeout_s, "Watchdog timeout");
  firmware->add_option("--wheel-mode", s.wheel_mode, "Wheel speed control")
      ->check(CLI::IsMember({"ff-pd", "ff-only", "pd-only"}));
  firmware->add_option("--wheel-kp", o.firmware.drive.wheel.kp, "[duty per m/s]");
  firmware->add_option("--wheel-ki", o.firmware.drive.wheel.ki, "[duty per m]");
  firmware->add_option("--wheel-kd", o.firmware.drive.wheel.kd, "[duty per m/s^2]");
  firmware->add_option("--gyrodometry-threshold-rad", o.firmware.drive.gyrodometry.threshold_rad,
                       "Per-loop |gyro - odometry| heading change above which gyrodometry takes "
                       "the gyro's (the firmware's default is the report's)");
}

}  // namespace

void add_options(CLI::App& app, CliSettings& s) {
  app.option_defaults()->always_capture_default();
  app.set_config("--config", "", "Read options from a TOML/INI file (keys = long option names)");
  app.allow_config_extras(CLI::config_extras_mode::error);
  add_run_options(app, s);
  add_command_options(app, s);
  add_pacing_and_noise_options(app, s);
  add_robot_group(app, s);
  add_motor_group(app, s);
  add_slip_group(app, s);
  add_sensor_group(app, s);
  add_firmware_group(app, s);
}

namespace {

// Applies the noise preset to every covered setting not given on the command line or in the
// config file: the explicit value wins.
void apply_preset(const CLI::App& app, CliSettings& s) {
  SimOptions preset = s.sim;
  apply_noise_preset(*parse_noise_preset(s.noise_preset), preset);
  SimOptions& o = s.sim;
  const struct {
    const char* option;
    double* field;
    double value;
  } covered[] = {
      {"--left-wheel-radius-m", &o.robot.left_wheel_radius_m, preset.robot.left_wheel_radius_m},
      {"--right-wheel-radius-m", &o.robot.right_wheel_radius_m, preset.robot.right_wheel_radius_m},
      {"--track-width-m", &o.robot.track_width_m, preset.robot.track_width_m},
      {"--slip-noise-std", &o.slip.noise_std, preset.slip.noise_std},
      {"--slip-noise-std-per-mps2", &o.slip.noise_std_per_mps2, preset.slip.noise_std_per_mps2},
      {"--slip-noise-std-per-radps", &o.slip.noise_std_per_radps, preset.slip.noise_std_per_radps},
      {"--motor-noise-fraction", &o.motors.noise_fraction, preset.motors.noise_fraction},
      {"--gyro-noise-density", &o.imu.gyro_noise_density_radps_per_sqrthz,
       preset.imu.gyro_noise_density_radps_per_sqrthz},
      {"--gyro-bias-radps", &o.imu.gyro_bias_radps, preset.imu.gyro_bias_radps},
      {"--gyro-bias-std-radps", &o.imu.gyro_bias_std_radps, preset.imu.gyro_bias_std_radps},
      {"--lidar-noise-m", &o.lidar.range_noise_std_m, preset.lidar.range_noise_std_m},
      {"--lidar-dropout", &o.lidar.dropout_probability, preset.lidar.dropout_probability},
  };
  for (const auto& c : covered) {
    if (app.count(c.option) == 0) *c.field = c.value;
  }
}

}  // namespace

void finish(const CLI::App& app, CliSettings& s) {
  SimOptions& o = s.sim;
  apply_preset(app, s);
  s.real_time_factor_given = app.count("--real-time-factor") > 0;
  s.square.rate_hz = s.command_rate_hz;
  if (!s.start.empty()) o.start_pose = {s.start[0], s.start[1], s.start[2]};
  if (!s.left_motor_fit.empty()) o.motors.left = fit_from(s.left_motor_fit, "--left-motor-fit");
  if (!s.right_motor_fit.empty()) {
    o.motors.right = fit_from(s.right_motor_fit, "--right-motor-fit");
  }
  for (const std::string& e : s.slip_events) o.slip.events.push_back(slip_event_from(e));
  if (!(std::isfinite(s.command_timeout_s) && s.command_timeout_s > 0.0 && s.command_timeout_s < 1e6)) {
    throw std::invalid_argument("--command-timeout-s must be in (0, 1e6) s");
  }
  o.firmware.drive.command_timeout_us = static_cast<uint64_t>(std::llround(s.command_timeout_s * 1e6));
  if (o.firmware.drive.command_timeout_us == 0) {
    throw std::invalid_argument("--command-timeout-s must be at least 1 us");
  }
  o.firmware.drive.wheel.mode = s.wheel_mode == "ff-only"   ? MBOT_WHEEL_MODE_FF_ONLY
                                : s.wheel_mode == "pd-only" ? MBOT_WHEEL_MODE_PD_ONLY
                                                            : MBOT_WHEEL_MODE_FF_PD;
  o.lidar.enabled = !s.no_lidar;
}

}  // namespace botlab::sim
