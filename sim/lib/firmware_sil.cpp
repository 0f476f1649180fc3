#include "sim/lib/firmware_sil.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mbot_core/odometry.h"

namespace botlab::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("firmware options: " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

mbot_drive_command_kind_t drive_kind(MotorCommand::Kind kind) {
  switch (kind) {
    case MotorCommand::Kind::kWheelSpeeds: return MBOT_DRIVE_CMD_WHEEL_VEL;
    case MotorCommand::Kind::kWheelDuties: return MBOT_DRIVE_CMD_WHEEL_DUTY;
    case MotorCommand::Kind::kBodyVelocity:
    case MotorCommand::Kind::kCalibrationRun: break;
  }
  return MBOT_DRIVE_CMD_BODY_VEL;
}

}  // namespace

TimestampUs FirmwareOptions::period_us() const { return static_cast<TimestampUs>(std::llround(1e6 / loop_rate_hz)); }

void FirmwareOptions::check() const {
  const FirmwareOptions& o = *this;
  require(positive(o.loop_rate_hz) && o.loop_rate_hz <= 1e5, "loop rate must be in (0, 1e5] Hz");
  const double period_us = 1e6 / o.loop_rate_hz;
  require(std::abs(period_us - std::round(period_us)) < 1e-9 * period_us,
          "loop period must be a whole number of microseconds");
  require(positive(o.max_command_trans_v_mps), "max command speed must be > 0 [m/s]");
  require(positive(o.max_command_angular_v_radps), "max command turn rate must be > 0 [rad/s]");
  require(mbot_calibration_is_valid(&o.calibration), "calibration is invalid");
  mbot_calib_sweep_t probe_sweep;
  mbot_calib_sweep_init(&probe_sweep);
  const mbot_calib_fit_params_t fit = mbot_calib_fit_default_params();
  require(mbot_calib_sweep_start(&probe_sweep, &o.calibration_sweep, &fit, &o.drive.left_encoder,
                                 &o.drive.right_encoder) == MBOT_OK,
          "calibration sweep parameters are invalid (mbot_calib_sweep_start refuses them)");
  mbot_drive_t probe;
  require(mbot_drive_init(&probe, &o.drive, &o.calibration) == MBOT_OK,
          "drive configuration is invalid (mbot_drive_init refuses it)");
}

FirmwareSil::FirmwareSil(const FirmwareOptions& options)
    : options_((options.check(), options)), dt_s_(static_cast<float>(us_to_seconds(options.period_us()))) {
  // check() has run mbot_drive_init on the same arguments, so this cannot fail.
  (void)mbot_drive_init(&drive_, &options_.drive, &options_.calibration);
  mbot_tick_totals_init(&totals_);
  mbot_calib_sweep_init(&sweep_);
}

bool FirmwareSil::within_limits(const MotorCommand& c) const {
  if (c.kind != MotorCommand::Kind::kBodyVelocity) return true;  // the drive limits the rest
  return !(std::abs(c.a) > options_.max_command_trans_v_mps) && !(std::abs(c.b) > options_.max_command_angular_v_radps);
}

bool FirmwareSil::accept(const MotorCommand& c, uint64_t now) {
  const bool sweeping = sweep_.state == MBOT_CALIB_SWEEP_RUNNING;
  if (c.kind == MotorCommand::Kind::kCalibrationRun) {
    if (sweeping) return false;
    // firmware.c's sweep_begin: the parameters were checked by check(), so this starts.
    const mbot_calib_fit_params_t fit = mbot_calib_fit_default_params();
    if (mbot_calib_sweep_start(&sweep_, &options_.calibration_sweep, &fit, &options_.drive.left_encoder,
                               &options_.drive.right_encoder) != MBOT_OK) {
      return false;
    }
    mbot_drive_stop(&drive_);
    return true;
  }
  if (!within_limits(c)) return false;
  const auto a = static_cast<float>(c.a);
  const auto b = static_cast<float>(c.b);
  if (sweeping) {
    if (c.kind != MotorCommand::Kind::kWheelDuties) return false;  // ignored while sweeping
    if (!std::isfinite(a) || !std::isfinite(b)) return false;
    mbot_calib_sweep_abort(&sweep_);
  }
  return mbot_drive_command(&drive_, drive_kind(c.kind), a, b, now) == MBOT_OK;
}

FirmwareTick FirmwareSil::tick(TimestampUs now_us, const FirmwareInputs& inputs,
                               const std::vector<MotorCommand>& commands) {
  const auto now = static_cast<uint64_t>(now_us);
  FirmwareTick out;
  out.utime = now_us;
  ++counters_.ticks;

  // 1, 2. Sensors.
  mbot_tick_totals_update(&totals_, &options_.drive, inputs.left_raw_ticks, inputs.right_raw_ticks, now);
  const auto gyro = static_cast<float>(inputs.gyro_z_radps);
  imu_yaw_rad_ = mbot_wrap_angle(imu_yaw_rad_ + gyro * dt_s_);

  // 3. Commands.
  for (const MotorCommand& c : commands) {
    ++(accept(c, now) ? counters_.commands_accepted : counters_.commands_rejected);
  }

  // 4. The drive loop.
  const mbot_drive_inputs_t in = {inputs.left_raw_ticks, inputs.right_raw_ticks, gyro, true, dt_s_, now};
  const mbot_status_t st = mbot_drive_step(&drive_, &in);
  if (st != MBOT_OK) {
    // Inputs here are finite and dt fixed and positive: a refusal is a bug, so stop the run.
    throw std::logic_error(std::string("mbot_drive_step refused its input: ") + mbot_status_str(st));
  }

  out.odometry = {drive_.pose.x_m, drive_.pose.y_m, drive_.pose.theta_rad};
  out.left = {drive_.left_setpoint_mps, drive_.left_speed_mps, drive_.left_duty};
  out.right = {drive_.right_setpoint_mps, drive_.right_speed_mps, drive_.right_duty};
  out.left_ticks = totals_.left_ticks;
  out.right_ticks = totals_.right_ticks;
  out.left_delta = totals_.left_delta;
  out.right_delta = totals_.right_delta;
  out.gyro_z_radps = gyro;
  out.imu_yaw_rad = imu_yaw_rad_;
  out.watchdog_stopped = drive_.timed_out;
  out.gyro_heading = drive_.heading_source == MBOT_HEADING_FROM_GYRO;
  // 5. Calibration mode replaces the drive's duties (mbot_fw_loop).
  if (sweep_.state == MBOT_CALIB_SWEEP_RUNNING) {
    float duty = 0.0f;
    (void)mbot_calib_sweep_step(&sweep_, inputs.left_raw_ticks, inputs.right_raw_ticks, dt_s_, &duty);
    out.left.duty = duty;
    out.right.duty = duty;
    out.calibrating = true;
  }
  if (out.watchdog_stopped) ++counters_.watchdog_stops;
  if (out.gyro_heading) ++counters_.gyro_heading_ticks;
  return out;
}

}  // namespace botlab::sim
