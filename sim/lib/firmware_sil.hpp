#pragma once
// The MBot firmware's control loop, software in the loop: every tick does what mbot_fw_loop
// (mbot_firmware/app/src/firmware.c) does on the RP2040 with the same portable code:
//   1. reads the raw encoder counters (int32, with the drive config's polarity: the right
//      motor is mounted mirrored, so its raw count runs backwards) and folds them into the
//      host's tick totals (mbot_tick_totals_update, what MBOT_ENCODERS carries);
//   2. reads the gyro z rate and integrates the IMU yaw, yaw = wrap(yaw + rate dt), as
//      firmware.c does;
//   3. hands the commands that arrived since the last tick to mbot_drive_command, which refuses
//      non-finite ones (counted here); commands beyond the absurd-command limits are dropped and
//      counted before it, as the host side's sanity check. Neither kind moves the robot or feeds
//      the 0.5 s watchdog;
//   4. runs mbot_drive_step (mbot_firmware/app/drive.h): encoder speeds, gyrodometry
//      (Borenstein & Feng 1996), the watchdog, body velocity -> wheel speeds with the
//      curvature-keeping limit, and the calibrated feedforward + PD wheel controllers. Its
//      duties are held until the next tick;
//   5. in calibration mode (a kCalibrationRun command: firmware.c's sweep_begin), steps the PWM
//      sweep of mbot_app/calib_sweep.h on the raw counters instead, and both motors get the
//      sweep's duty. As on the robot, velocity and wheel-speed commands are ignored while it
//      runs (counted rejected) and a duty command aborts it; the finished sweep (its samples and
//      fit) stays readable in calibration_sweep(). The sweep's parameters are
//      FirmwareOptions::calibration_sweep (the firmware's defaults unless changed).
// The firmware's float arithmetic is what the robot runs; conversions to double happen here.
#include <cstdint>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "mbot_app/calib_sweep.h"
#include "mbot_app/drive.h"
#include "mbot_app/telemetry.h"
#include "mbot_core/calibration.h"
#include "sim/lib/commands.hpp"

namespace botlab::sim {

struct FirmwareOptions {
  // 100 Hz: the RP2040 firmware's loop (BOARD_LOOP_PERIOD_US), which publishes odometry,
  // encoders and IMU every iteration. The gyrodometry threshold is per iteration, so it is tied
  // to this rate.
  double loop_rate_hz = 100.0;  // > 0, period a whole number of microseconds
  // Commands beyond these are absurd and dropped (the robot tops out near 0.9 m/s).
  double max_command_trans_v_mps = 2.0;       // > 0
  double max_command_angular_v_radps = 20.0;  // > 0
  // The firmware's configuration and calibration: its defaults (MBot Classic, the report's fits,
  // 0.8 m/s wheel limit, 0.5 s command timeout, right encoder polarity -1).
  mbot_drive_config_t drive = mbot_drive_default_config();
  mbot_calibration_t calibration = mbot_calibration_default();
  mbot_calib_sweep_params_t calibration_sweep = mbot_calib_sweep_default_params();

  TimestampUs period_us() const;

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

struct FirmwareInputs {
  int32_t left_raw_ticks = 0;  // the encoder counters as wired (polarity not applied)
  int32_t right_raw_ticks = 0;
  double gyro_z_radps = 0.0;  // IMU sample
};

struct WheelTelemetry {
  double setpoint_mps = 0.0;  // after the wheel speed limit
  double measured_mps = 0.0;  // encoder speed over the last tick
  double duty = 0.0;          // output
};

struct FirmwareTick {
  TimestampUs utime = 0;
  Pose2 odometry;  // gyrodometry pose, odometry frame (starts at 0, 0, 0)
  WheelTelemetry left;
  WheelTelemetry right;
  int64_t left_ticks = 0;  // host tick totals, polarity applied (forward counts up)
  int64_t right_ticks = 0;
  int32_t left_delta = 0;  // change since the previous tick
  int32_t right_delta = 0;
  double gyro_z_radps = 0.0;
  double imu_yaw_rad = 0.0;       // the firmware's integrated gyro
  bool watchdog_stopped = false;  // the watchdog stopped the motors this tick
  bool gyro_heading = false;      // gyrodometry took the gyro's heading change this tick
  bool calibrating = false;       // the calibration sweep set the duties this tick
};

struct FirmwareCounters {
  uint64_t ticks = 0;
  uint64_t commands_accepted = 0;
  uint64_t commands_rejected = 0;  // non-finite or absurd
  uint64_t watchdog_stops = 0;     // times the watchdog stopped a command
  uint64_t gyro_heading_ticks = 0;
};

class FirmwareSil {
 public:
  explicit FirmwareSil(const FirmwareOptions& options);

  // One loop iteration at now_us with the sensors' current values and the commands that
  // arrived since the previous tick. Ticks come every period_us().
  FirmwareTick tick(TimestampUs now_us, const FirmwareInputs& inputs, const std::vector<MotorCommand>& commands);

  const FirmwareCounters& counters() const { return counters_; }
  // The last calibration sweep: IDLE before any, RUNNING, then DONE (result valid), FAILED or
  // ABORTED, with its samples.
  const mbot_calib_sweep_t& calibration_sweep() const { return sweep_; }
  // Encoder polarity of the drive config: raw counter = polarity x forward ticks.
  int32_t left_polarity() const { return options_.drive.left_encoder.polarity; }
  int32_t right_polarity() const { return options_.drive.right_encoder.polarity; }

 private:
  bool within_limits(const MotorCommand& command) const;
  bool accept(const MotorCommand& command, uint64_t now_us);

  FirmwareOptions options_;
  float dt_s_;
  mbot_drive_t drive_;
  mbot_tick_totals_t totals_;
  float imu_yaw_rad_ = 0.0f;
  mbot_calib_sweep_t sweep_;
  FirmwareCounters counters_;
};

}  // namespace botlab::sim
