#include "botlab/slam/gyro_odometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace botlab::slam {
namespace {

// 25 Hz odometry and gyro with equal utimes, the gyro message just after the odometry message
// (as in the 2017 logs). The robot stands still for 2 s, then turns at 1 rad/s for 2 s while
// driving at 0.1 m/s; the odometry sees only 90 % of the turn (slip), the gyro has a bias.
struct Drive {
  double turn_rate(double t) const { return t < 2.0 ? 0.0 : (t < 4.0 ? 1.0 : 0.0); }
  double speed(double t) const { return t < 2.0 ? 0.0 : 0.1; }
};

TEST(GyroOdometry, HeadingFollowsTheGyroWithItsBiasRemoved) {
  const Drive d;
  const double bias = 0.01;
  GyroOdometry fusion;
  Pose2 odometry, truth;
  std::vector<StampedPose2> fused;
  for (int k = 0; k <= 150; ++k) {
    const double t = k * 0.04;
    if (k > 0) {
      const double dt = 0.04;
      truth = truth.compose({d.speed(t) * dt, 0.0, d.turn_rate(t) * dt});
      odometry = odometry.compose({d.speed(t) * dt, 0.0, 0.9 * d.turn_rate(t) * dt});
    }
    for (const StampedPose2& p : fusion.add_odometry({seconds_to_us(t), odometry})) fused.push_back(p);
    for (const StampedPose2& p : fusion.add_odometry({seconds_to_us(t), odometry})) fused.push_back(p);  // repeat
    for (const StampedPose2& p : fusion.add_gyro(seconds_to_us(t), d.turn_rate(t) + bias)) fused.push_back(p);
  }
  ASSERT_EQ(fused.size(), 151u);
  EXPECT_NEAR(fusion.bias_radps(), bias, 1e-9);
  EXPECT_NEAR(fused.back().pose.theta, truth.theta, 0.05);  // the odometry is 0.2 rad short
  EXPECT_LT(std::abs(fused.back().pose.theta - truth.theta), std::abs(odometry.theta - truth.theta) / 4);
  EXPECT_NEAR(distance(fused.back().pose, truth), 0.0, 0.01);
  EXPECT_EQ(fusion.counters().dropped, 151u);        // the repeats
  EXPECT_GE(fusion.counters().intervals_gyro, 50u);  // every interval of the turn
}

TEST(GyroOdometry, WithoutAGyroOdometryPassesAtOnce) {
  GyroOdometry fusion;
  for (int k = 0; k <= 20; ++k) {
    const auto out = fusion.add_odometry({k * 40000, {0.01 * k, 0.0, 0.02 * k}});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].pose.theta, 0.02 * k, 1e-12);
  }
  EXPECT_EQ(fusion.counters().intervals_no_gyro, 20u);
  EXPECT_TRUE(fusion.finish().empty());
}

TEST(GyroOdometry, AGyroThatStopsIsWaitedForThenOdometryPasses) {
  GyroOdometryOptions o;
  o.max_gyro_wait_s = 0.2;
  GyroOdometry fusion(o);
  std::size_t released = 0;
  for (int k = 0; k <= 20; ++k) {
    released += fusion.add_odometry({k * 40000, {0.01 * k, 0.0, 0.02 * k}}).size();
    if (k <= 2) released += fusion.add_gyro(k * 40000, 1.0).size();  // 1 rad/s, then silence
  }
  EXPECT_EQ(released, 15u);  // the gyro's and those more than 0.2 s older than the newest
  const std::vector<StampedPose2> rest = fusion.finish();
  ASSERT_EQ(rest.size(), 6u);
  EXPECT_NEAR(rest.back().pose.theta, 0.04 * 2 + 0.02 * 18, 1e-9);  // two gyro intervals of 0.04 rad
  EXPECT_EQ(fusion.counters().intervals_gyro, 2u);
  EXPECT_EQ(fusion.counters().intervals_no_gyro, 18u);
}

TEST(GyroOdometry, AGapInTheGyroKeepsTheOdometryHeadingOverIt) {
  // The gyro (1 rad/s, every 10 ms) falls silent from 0.2 s to 1.0 s; the odometry turns 0.5 rad/s.
  GyroOdometry fusion;
  for (int k = 0; k <= 140; ++k) {
    if (k <= 20 || k >= 100) fusion.add_gyro(k * 10000, 1.0);
  }
  std::vector<StampedPose2> fused;
  for (int k = 0; k <= 35; ++k) {
    for (const StampedPose2& p : fusion.add_odometry({k * 40000, {0.01 * k, 0.0, 0.02 * k}})) fused.push_back(p);
  }
  ASSERT_EQ(fused.size(), 36u);
  // 5 gyro intervals before the gap, 20 that span it (odometry's 0.02 rad each), 10 after:
  // 0.2 + 0.4 + 0.4 rad, where the trapezoid across the gap would have made it 1.4 rad.
  EXPECT_NEAR(fused[5].pose.theta, 0.2, 1e-9);
  EXPECT_NEAR(fused[25].pose.theta, 0.6, 1e-9);
  EXPECT_NEAR(fused.back().pose.theta, 1.0, 1e-9);
  EXPECT_EQ(fusion.counters().intervals_gyro, 15u);
  EXPECT_EQ(fusion.counters().intervals_gyro_gap, 20u);
  EXPECT_EQ(fusion.counters().intervals_no_gyro, 0u);
}

TEST(GyroOdometry, BadOptionsAreRefused) {
  GyroOdometryOptions o;
  o.bias_time_constant_s = 0.0;
  EXPECT_THROW(GyroOdometry{o}, std::invalid_argument);
  GyroOdometryOptions gap;
  gap.max_gyro_gap_s = std::nan("");
  EXPECT_THROW(GyroOdometry{gap}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam
