#include "sim/experiments/gyrodometry_experiment.hpp"

#include <cmath>
#include <limits>

#include "mbot_core/encoder.h"
#include "mbot_core/odometry.h"
#include "sim/lib/scripts.hpp"

namespace botlab::sim::experiments {
namespace {

class Recorder : public SimObserver {
 public:
  Recorder(const Pose2& start, const mbot_drive_config_t& drive) : start_(start), drive_(drive) {
    // The host's tick totals have the polarity applied already: convert with polarity +1.
    left_ = drive.left_encoder;
    right_ = drive.right_encoder;
    left_.polarity = 1;
    right_.polarity = 1;
  }
  void on_firmware_tick(const FirmwareTick& tick, const WheelTruth&) override {
    const float dsl = mbot_encoder_ticks_to_m(&left_, tick.left_delta);
    const float dsr = mbot_encoder_ticks_to_m(&right_, tick.right_delta);
    (void)mbot_odometry_update(&plain_, dsl, dsr, drive_.wheel_base_m);
    series.t_s.push_back(us_to_seconds(tick.utime));
    series.plain_heading_rad.push_back(plain_.theta_rad);
    series.gyro_heading_rad.push_back(tick.odometry.theta);
    series.gyro_used.push_back(tick.gyro_heading ? 1.0 : 0.0);
    gyro_updates += tick.gyro_heading ? 1 : 0;
  }
  // TRUE_POSE comes right after the tick at the same time (100 Hz both).
  void on_true_pose(const StampedPose2& p) override { series.true_heading_rad.push_back(start_.between(p.pose).theta); }
  GyrodometrySeries series;
  uint64_t gyro_updates = 0;

 private:
  Pose2 start_;
  mbot_drive_config_t drive_;
  mbot_encoder_params_t left_;
  mbot_encoder_params_t right_;
  mbot_pose2_t plain_{0.0f, 0.0f, 0.0f};
};

// Heading error at the sample nearest t_s.
double error_at(const GyrodometrySeries& s, const std::vector<double>& estimate, double t_s) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (std::abs(s.t_s[i] - t_s) < std::abs(s.t_s[best] - t_s)) best = i;
  }
  return angle_diff(estimate[best], s.true_heading_rad[best]);
}

}  // namespace

GyrodometryResult run_gyrodometry_experiment(const RunSetup& setup, const GyrodometryOptions& options) {
  GyrodometryResult result;
  result.options = options;
  for (std::size_t k = 0; k < options.thresholds_rad.size(); ++k) {
    SimOptions o = base_options(setup, {-4.0, 0.0, 0.0});
    o.lidar.enabled = false;
    o.slip.events = options.bumps;
    o.firmware.drive.gyrodometry.threshold_rad = options.thresholds_rad[k];
    CommandList commands(constant_script(options.speed_mps, 0.0, options.duration_s, 20.0));
    Simulation sim(open_arena(), o, commands);
    Recorder rec(o.start_pose, o.firmware.drive);
    sim.add_observer(rec);
    if (k + 1 == options.thresholds_rad.size()) {
      for (SimObserver* obs : setup.observers) sim.add_observer(*obs);
    }
    sim.run_until(seconds_to_us(options.duration_s));

    GyrodometryRun run;
    run.threshold_rad = options.thresholds_rad[k];
    run.gyro_updates = rec.gyro_updates;
    const GyrodometrySeries& s = rec.series;
    for (const SlipEvent& b : options.bumps) {
      const double before = b.start_s - 0.1;
      const double after = b.start_s + b.duration_s + 0.3;
      run.plain_bump_error_rad +=
          std::abs(error_at(s, s.plain_heading_rad, after) - error_at(s, s.plain_heading_rad, before));
      run.gyro_bump_error_rad +=
          std::abs(error_at(s, s.gyro_heading_rad, after) - error_at(s, s.gyro_heading_rad, before));
    }
    run.ratio = run.gyro_bump_error_rad > 0.0 ? run.plain_bump_error_rad / run.gyro_bump_error_rad
                                              : std::numeric_limits<double>::infinity();
    run.plain_final_error_rad = std::abs(angle_diff(s.plain_heading_rad.back(), s.true_heading_rad.back()));
    run.gyro_final_error_rad = std::abs(angle_diff(s.gyro_heading_rad.back(), s.true_heading_rad.back()));
    run.series = rec.series;
    result.runs.push_back(std::move(run));
  }
  return result;
}

}  // namespace botlab::sim::experiments
