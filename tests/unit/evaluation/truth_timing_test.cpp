#include "botlab/evaluation/truth_timing.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace botlab::evaluation {
namespace {

// A robot that turns back and forth (heading 1.2 sin(0.9 t) + 0.4 sin(2.3 t)) while driving.
Pose2 robot_at(double t_s) {
  const double heading = 1.2 * std::sin(0.9 * t_s) + 0.4 * std::sin(2.3 * t_s);
  return {0.1 * t_s, 0.05 * std::sin(t_s), heading};
}

// Odometry: 25 Hz on the robot clock, each message twice (as in the 2017 logs).
std::vector<StampedPose2> odometry(double seconds) {
  std::vector<StampedPose2> out;
  for (double t = 0.0; t <= seconds; t += 0.04) {
    out.push_back({seconds_to_us(t), robot_at(t)});
    out.push_back(out.back());
  }
  return out;
}

TEST(TruthTiming, ConstantLagIsFound) {
  std::vector<StampedPose2> truth;
  const double lag_s = 0.37;
  for (double t = 0.0; t <= 20.0; t += 0.01) truth.push_back({seconds_to_us(t + lag_s), robot_at(t)});
  const auto fit = estimate_truth_lag(truth, odometry(20.0));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->lag_s, lag_s, 0.006);
  EXPECT_LT(fit->rms_rate_error_radps, 0.02);
}

TEST(TruthTiming, NoTurningNoLag) {
  std::vector<StampedPose2> straight, truth;
  for (double t = 0.0; t <= 10.0; t += 0.04) straight.push_back({seconds_to_us(t), {0.1 * t, 0.0, 0.3}});
  for (double t = 0.0; t <= 10.0; t += 0.01) truth.push_back({seconds_to_us(t + 0.2), {0.1 * t, 0.0, 0.3}});
  EXPECT_FALSE(estimate_truth_lag(truth, straight));
  EXPECT_FALSE(retime_truth(truth, straight));
}

// Frames measured every 10 ms (some lost), delivered in bursts every 0.1 s with a latency that
// grows to 0.9 s and drains again: the arrival times are far from the measurement times, the
// constant lag cannot fix them, and re-timing by frame index recovers them to a few ms.
TEST(TruthTiming, RetimingRecoversBurstyVaryingLatency) {
  std::vector<StampedPose2> truth;
  std::vector<double> measured_s;
  int frame = 0;
  for (double t = 0.0; t <= 24.0; t += 0.01, ++frame) {
    if (frame % 37 == 0) continue;  // a lost frame
    const double latency_s = 0.25 + 0.65 * std::exp(-std::pow((t - 12.0) / 2.5, 2));
    const double burst_s = std::ceil((t + latency_s) / 0.1) * 0.1;  // delivered at the next 0.1 s
    const double arrival_s = burst_s + 0.002 * std::fmod(t, 0.1) / 0.01;
    truth.push_back({seconds_to_us(arrival_s), robot_at(t)});
    measured_s.push_back(t);
  }
  const std::vector<StampedPose2> odo = odometry(24.0);
  const auto retimed = retime_truth(truth, odo);
  ASSERT_TRUE(retimed);
  ASSERT_EQ(retimed->poses.size(), truth.size());
  double sum_sq = 0.0, constant_sum_sq = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (measured_s[k] < 1.0 || measured_s[k] > 23.0) continue;  // the ends are fitted less well
    const double e = us_to_seconds(retimed->poses[k].utime) - measured_s[k];
    const double c = us_to_seconds(truth[k].utime) - retimed->initial_lag_s - measured_s[k];
    sum_sq += e * e;
    constant_sum_sq += c * c;
    ++n;
  }
  const double rms_s = std::sqrt(sum_sq / static_cast<double>(n));
  const double constant_rms_s = std::sqrt(constant_sum_sq / static_cast<double>(n));
  EXPECT_LT(rms_s, 0.02);
  EXPECT_GT(constant_rms_s, 5 * rms_s);
  EXPECT_LT(retimed->rms_rate_error_radps, retimed->initial_rms_rate_error_radps / 3);
  for (std::size_t k = 1; k < retimed->poses.size(); ++k)
    EXPECT_GT(retimed->poses[k].utime, retimed->poses[k - 1].utime);
  // Windows show the lag is not constant.
  const auto windows = windowed_truth_lags(truth, odo, 3.0, 1.0);
  ASSERT_FALSE(windows.empty());
  double lo = 10, hi = 0;
  for (const WindowedLag& w : windows) {
    lo = std::min(lo, w.fit.lag_s);
    hi = std::max(hi, w.fit.lag_s);
  }
  EXPECT_GT(hi - lo, 0.4);
}

TEST(TruthTiming, BadOptionsAreRefused) {
  TruthTimingOptions o;
  o.knot_spacing_samples = 1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.min_period_fraction = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::evaluation
