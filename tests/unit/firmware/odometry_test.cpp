#include "mbot_core/odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mbot_core/gyrodometry.h"
#include "mbot_core/params.h"

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kB = MBOT_CLASSIC_WHEEL_BASE_M;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

TEST(WrapAngle, LandsInHalfOpenInterval) {
  EXPECT_FLOAT_EQ(mbot_wrap_angle(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(mbot_wrap_angle(kPi), kPi);
  EXPECT_FLOAT_EQ(mbot_wrap_angle(-kPi), kPi);  // -pi is excluded
  EXPECT_NEAR(mbot_wrap_angle(3.0f * kPi), kPi, 1e-5f);
  EXPECT_NEAR(mbot_wrap_angle(-1.5f * kPi), 0.5f * kPi, 1e-6f);
  EXPECT_NEAR(mbot_wrap_angle(2.0f * kPi + 0.1f), 0.1f, 1e-6f);
  for (float a = -1000.0f; a < 1000.0f; a += 0.37f) {
    const float w = mbot_wrap_angle(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    ASSERT_NEAR(std::cos(w), std::cos(a), 2e-4f) << a;
    ASSERT_NEAR(std::sin(w), std::sin(a), 2e-4f) << a;
  }
  EXPECT_TRUE(std::isnan(mbot_wrap_angle(kNan)));
  EXPECT_TRUE(std::isnan(mbot_wrap_angle(INFINITY)));
}

TEST(Odometry, StraightDriveKeepsHeading) {
  mbot_pose2_t pose{0.0f, 0.0f, 0.0f};
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(mbot_odometry_update(&pose, 0.002f, 0.002f, kB), MBOT_OK);
  }
  EXPECT_EQ(pose.theta_rad, 0.0f);
  EXPECT_EQ(pose.y_m, 0.0f);
  EXPECT_NEAR(pose.x_m, 2.0f, 1e-4f);
}

TEST(Odometry, PureRotationKeepsPosition) {
  mbot_pose2_t pose{0.5f, -0.25f, 0.0f};
  const float dtheta = 0.01f;
  for (int i = 0; i < 1000; ++i) {  // ~1.6 turns, through the +-pi wrap
    ASSERT_EQ(mbot_odometry_update(&pose, -0.5f * kB * dtheta, 0.5f * kB * dtheta, kB), MBOT_OK);
    ASSERT_GT(pose.theta_rad, -kPi);
    ASSERT_LE(pose.theta_rad, kPi);
  }
  EXPECT_EQ(pose.x_m, 0.5f);
  EXPECT_EQ(pose.y_m, -0.25f);
  EXPECT_NEAR(pose.theta_rad, mbot_wrap_angle(10.0f), 1e-3f);
}

TEST(Odometry, SquareCloses) {
  mbot_pose2_t pose{0.0f, 0.0f, 0.0f};
  const float turn_step = (kPi / 2.0f) / 50.0f;
  for (int side = 0; side < 4; ++side) {
    for (int i = 0; i < 100; ++i) ASSERT_EQ(mbot_odometry_update(&pose, 0.01f, 0.01f, kB), MBOT_OK);
    for (int i = 0; i < 50; ++i) {
      ASSERT_EQ(mbot_odometry_update(&pose, -0.5f * kB * turn_step, 0.5f * kB * turn_step, kB), MBOT_OK);
    }
  }
  EXPECT_NEAR(pose.x_m, 0.0f, 1e-4f);
  EXPECT_NEAR(pose.y_m, 0.0f, 1e-4f);
  EXPECT_NEAR(std::sin(pose.theta_rad), 0.0f, 1e-4f);
  EXPECT_GT(std::cos(pose.theta_rad), 0.0f);
}

TEST(Odometry, ConstantWheelSpeedsTraceACircleThatCloses) {
  const float radius = 0.5f;
  const int steps = 1000;
  const float dtheta = 2.0f * kPi / steps;
  const float dsl = (radius - 0.5f * kB) * dtheta;
  const float dsr = (radius + 0.5f * kB) * dtheta;
  mbot_pose2_t pose{0.0f, 0.0f, 0.0f};  // centre at (0, radius): turning left
  for (int i = 0; i < steps; ++i) {
    ASSERT_EQ(mbot_odometry_update(&pose, dsl, dsr, kB), MBOT_OK);
    ASSERT_NEAR(std::hypot(pose.x_m, pose.y_m - radius), radius, 1e-3f);
  }
  EXPECT_NEAR(pose.x_m, 0.0f, 1e-3f);
  EXPECT_NEAR(pose.y_m, 0.0f, 1e-3f);
}

TEST(Odometry, RefusesNonFiniteInputKeepingPose) {
  mbot_pose2_t pose{1.0f, 2.0f, 0.5f};
  EXPECT_EQ(mbot_odometry_update(&pose, kNan, 0.01f, kB), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_odometry_update(&pose, 0.01f, INFINITY, kB), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_odometry_update(&pose, 0.01f, 0.01f, 0.0f), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_odometry_update(&pose, 0.01f, 0.01f, kNan), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_pose_integrate(&pose, 0.01f, kNan), MBOT_ERR_NONFINITE);
  EXPECT_EQ(pose.x_m, 1.0f);
  EXPECT_EQ(pose.y_m, 2.0f);
  EXPECT_EQ(pose.theta_rad, 0.5f);
  mbot_pose2_t bad{kNan, 0.0f, 0.0f};
  EXPECT_EQ(mbot_odometry_update(&bad, 0.01f, 0.01f, kB), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_odometry_update(nullptr, 0.01f, 0.01f, kB), MBOT_ERR_NULL);
}

// Straight drive at 0.3 m/s, 100 Hz, for 2 s; at 0.5 s the right wheel's encoder jumps 3 cm
// (a bump or slip) while the robot does not turn. The gyro reports the true heading change,
// zero, plus noise.
TEST(Gyrodometry, RejectsABumpThatFoolsOdometry) {
  const mbot_gyrodometry_params_t p = mbot_gyrodometry_default_params();
  std::mt19937 rng(42);
  std::normal_distribution<float> gyro_noise(0.0f, 2e-4f);
  mbot_pose2_t odo{0.0f, 0.0f, 0.0f};
  mbot_pose2_t gyrodo{0.0f, 0.0f, 0.0f};
  int gyro_used = 0;
  for (int i = 0; i < 200; ++i) {
    const float dsl = 0.003f;
    const float dsr = 0.003f + (i == 50 ? 0.03f : 0.0f);
    ASSERT_EQ(mbot_odometry_update(&odo, dsl, dsr, kB), MBOT_OK);
    mbot_heading_source_t src = MBOT_HEADING_FROM_ODOMETRY;
    ASSERT_EQ(mbot_gyrodometry_update(&p, &gyrodo, dsl, dsr, gyro_noise(rng), kB, &src), MBOT_OK);
    if (src == MBOT_HEADING_FROM_GYRO) ++gyro_used;
  }
  EXPECT_EQ(gyro_used, 1);
  EXPECT_GT(std::fabs(odo.theta_rad), 0.15f);
  EXPECT_LT(std::fabs(gyrodo.theta_rad), std::fabs(odo.theta_rad) / 5.0f);
  EXPECT_LT(std::fabs(gyrodo.y_m), std::fabs(odo.y_m) / 5.0f);
}

TEST(Gyrodometry, GyroBiasDoesNotAccumulateWhileOdometryAgrees) {
  const mbot_gyrodometry_params_t p = mbot_gyrodometry_default_params();
  mbot_pose2_t pose{0.0f, 0.0f, 0.0f};
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(mbot_gyrodometry_update(&p, &pose, 0.003f, 0.003f, 0.002f, kB, nullptr), MBOT_OK);
  }
  EXPECT_EQ(pose.theta_rad, 0.0f);
}

TEST(Gyrodometry, GyroIsIgnoredWhenTheWheelsDoNotMove) {
  const mbot_gyrodometry_params_t p = mbot_gyrodometry_default_params();
  mbot_pose2_t pose{1.0f, 1.0f, 0.3f};
  mbot_heading_source_t src = MBOT_HEADING_FROM_GYRO;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(mbot_gyrodometry_update(&p, &pose, 0.0f, 0.0f, 0.5f, kB, &src), MBOT_OK);
    ASSERT_EQ(src, MBOT_HEADING_FROM_ODOMETRY);
  }
  EXPECT_EQ(pose.theta_rad, 0.3f);
  EXPECT_EQ(pose.x_m, 1.0f);
  // Sub-tick jitter of both wheels still counts as stationary.
  ASSERT_EQ(mbot_gyrodometry_update(&p, &pose, 5e-5f, -5e-5f, 0.5f, kB, &src), MBOT_OK);
  EXPECT_EQ(src, MBOT_HEADING_FROM_ODOMETRY);
  EXPECT_NEAR(pose.theta_rad, 0.3f, 1e-3f);
}

TEST(Gyrodometry, ThresholdIsOnThePerUpdateDifference) {
  const mbot_gyrodometry_params_t p = mbot_gyrodometry_default_params();
  float out = 0.0f;
  mbot_heading_source_t src = MBOT_HEADING_FROM_ODOMETRY;
  ASSERT_EQ(mbot_gyrodometry_select(&p, 0.01f, 0.01f, 0.0f, 0.9f * p.threshold_rad, &out, &src), MBOT_OK);
  EXPECT_EQ(src, MBOT_HEADING_FROM_ODOMETRY);
  EXPECT_EQ(out, 0.0f);
  ASSERT_EQ(mbot_gyrodometry_select(&p, 0.01f, 0.01f, 0.0f, 1.1f * p.threshold_rad, &out, &src), MBOT_OK);
  EXPECT_EQ(src, MBOT_HEADING_FROM_GYRO);
  EXPECT_EQ(out, 1.1f * p.threshold_rad);
  EXPECT_FLOAT_EQ(p.threshold_rad, 0.005f);
}

TEST(Gyrodometry, RefusesNonFiniteInputAndBadParams) {
  mbot_gyrodometry_params_t p = mbot_gyrodometry_default_params();
  mbot_pose2_t pose{1.0f, 2.0f, 0.5f};
  EXPECT_EQ(mbot_gyrodometry_update(&p, &pose, 0.01f, 0.01f, kNan, kB, nullptr), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_gyrodometry_update(&p, &pose, kNan, 0.01f, 0.0f, kB, nullptr), MBOT_ERR_NONFINITE);
  p.threshold_rad = 0.0f;
  EXPECT_EQ(mbot_gyrodometry_update(&p, &pose, 0.01f, 0.01f, 0.0f, kB, nullptr), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(pose.x_m, 1.0f);
  EXPECT_EQ(pose.theta_rad, 0.5f);
}

}  // namespace
