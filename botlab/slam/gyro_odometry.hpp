#pragma once
// Odometry with the heading from a gyro: wheel odometry's translation, and each interval's
// heading change from the integrated, bias-corrected yaw rate of a gyro on the robot clock.
// Wheel odometry's heading is the part that suffers from slip (on sweep_drive_square it
// accumulates 0.16 rad over 4.6 rad of turning, the gyro 0.04 rad). Gyrodometry in the sense of
// J. Borenstein and L. Feng, ICRA 1996 (see mbot_firmware/core/include/mbot_core/gyrodometry.h):
// here the gyro is taken for every interval in which the robot moves (switch_threshold_rad 0),
// or only when the two heading changes differ by more than switch_threshold_rad (the paper's
// rule); while the odometry stands still its heading change (0) is kept and the gyro's mean rate
// updates the bias estimate (exponential average with time constant bias_time_constant_s).
// Poses are released once the gyro covers their time; when the gyro is more than
// max_gyro_wait_s behind, or before any gyro sample has come, the odometry's own heading change
// is used (and counted), so a robot without a gyro loses nothing but the gyro. An interval over
// which consecutive gyro samples lie more than max_gyro_gap_s apart (lost IMU messages, a stalled
// serial link) keeps the odometry's heading change too (and is counted): the trapezoid rule would
// otherwise invent a rate for the whole gap from the samples at its two ends.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::slam {

struct GyroOdometryOptions {
  double switch_threshold_rad = 0.0;
  double standstill_speed_mps = 0.005;
  double standstill_turn_radps = 0.02;
  double bias_time_constant_s = 5.0;
  double max_gyro_wait_s = 0.5;
  double max_gyro_gap_s = 0.25;  // the MBot IMU reports at 100 Hz or more: 0.25 s is many lost samples

  void check() const;  // throws std::invalid_argument
};

struct GyroOdometryCounters {
  uint64_t gyro_samples = 0;
  uint64_t intervals_gyro = 0;      // heading change from the gyro
  uint64_t intervals_odometry = 0;  // from the odometry (still, below the threshold)
  uint64_t intervals_no_gyro = 0;   // from the odometry: the gyro did not cover them in time
  uint64_t intervals_gyro_gap = 0;  // from the odometry: the gyro samples over them have a gap
  uint64_t dropped = 0;             // odometry or gyro samples not later than the previous
};

class GyroOdometry {
 public:
  explicit GyroOdometry(GyroOdometryOptions options = {});

  // Each returns the fused poses released by the new sample, in time order.
  std::vector<StampedPose2> add_odometry(const StampedPose2& odometry);
  std::vector<StampedPose2> add_gyro(TimestampUs utime, double yaw_rate_radps);
  // End of input: releases every waiting pose (those the gyro does not cover with odometry's heading).
  std::vector<StampedPose2> finish();

  double bias_radps() const { return bias_radps_; }
  const GyroOdometryCounters& counters() const { return counters_; }

 private:
  std::vector<StampedPose2> release(bool at_end = false);
  // The integral of the bias-corrected rate over [from, to]; nullopt unless the gyro covers it.
  std::optional<double> gyro_turn_rad(TimestampUs from, TimestampUs to) const;
  // Whether two consecutive gyro samples among those spanning [from, to] (the last at or before
  // from through the first at or after to) lie more than max_gyro_gap_s apart.
  bool gyro_gap(TimestampUs from, TimestampUs to) const;

  struct GyroSample {
    TimestampUs utime;
    double rate_radps;
  };
  GyroOdometryOptions options_;
  std::deque<GyroSample> gyro_;
  std::deque<StampedPose2> pending_;           // odometry not yet fused, oldest first
  std::optional<StampedPose2> last_odometry_;  // the raw odometry of the last fused pose
  std::optional<StampedPose2> last_fused_;
  std::optional<double> bias_estimate_;
  double bias_radps_ = 0.0;
  GyroOdometryCounters counters_;
};

}  // namespace botlab::slam
