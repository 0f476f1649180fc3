#include "botlab/evaluation/trajectory_comparison.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace botlab::evaluation {
namespace {

Pose2 apply(const Pose2& p, double forward_m, double turn_rad) {
  return p.compose({forward_m, 0.0, turn_rad}).wrapped();
}

TEST(TrajectoryErrors, RmsOfKnownOffsetsAgainstInterpolatedTruth) {
  const std::vector<StampedPose2> truth{{0, {0, 0, 0}}, {100000, {1, 0, 0}}};
  const std::vector<StampedPose2> est{
      {50000, {0.5 + 0.03, 0.04, 0.1}}, {100000, {1.0 - 0.03, -0.04, -0.1}}, {200000, {9, 9, 9}}};
  const TrajectoryErrors e = compare_trajectories(est, truth);
  EXPECT_EQ(e.compared, 2u);
  EXPECT_EQ(e.skipped, 1u);
  EXPECT_NEAR(e.rms_x_m, 0.03, 1e-12);
  EXPECT_NEAR(e.rms_y_m, 0.04, 1e-12);
  EXPECT_NEAR(e.rms_distance_m, 0.05, 1e-12);
  EXPECT_NEAR(e.rms_heading_rad, 0.1, 1e-12);
  EXPECT_NEAR(e.final_distance_m, 0.05, 1e-12);
  EXPECT_EQ(e.final_estimate.utime, 100000);
}

TEST(TrajectoryErrors, SkipsTruthGaps) {
  const std::vector<StampedPose2> truth{{0, {}}, {2000000, {}}};
  const TrajectoryErrors e = compare_trajectories({{1000000, {}}}, truth);
  EXPECT_EQ(e.compared, 0u);
}

TEST(TrajectoryErrors, FirstPoseAlignmentRemovesAFrameOffset) {
  const Pose2 frame{0.755, 0.878, 0.3};
  std::vector<StampedPose2> est, truth;
  for (int i = 0; i <= 10; ++i) {
    const Pose2 p{0.1 * i, 0.02 * i, 0.05 * i};
    est.push_back({i * 10000, p});
    truth.push_back({i * 10000, frame.compose(p)});
  }
  EXPECT_GT(compare_trajectories(est, truth).rms_distance_m, 0.5);
  const TrajectoryErrors aligned = compare_trajectories(est, truth, {0.1, TrajectoryAlignment::kFirstPose, {}});
  EXPECT_NEAR(aligned.rms_distance_m, 0.0, 1e-9);
  EXPECT_NEAR(aligned.rms_heading_rad, 0.0, 1e-9);
}

// A robot that drives, turns in place twice and drives again, tracked at a point 3 cm behind
// and 4 cm right of its rotation centre by a truth system zeroed at that point.
TEST(TrajectoryErrors, TrackedPointIsFoundFromTurnsInPlaceAndRemoved) {
  const Point2 point{-0.03, -0.04};
  std::vector<StampedPose2> robot, truth;
  Pose2 pose;
  for (int i = 0; i < 400; ++i) {
    const double t = i * 0.01;
    if (t < 1.0 || (t >= 2.0 && t < 2.5))
      pose = apply(pose, 0.003, 0.0);
    else
      pose = apply(pose, 0.0, 0.01);  // 1 rad/s in place
    robot.push_back({seconds_to_us(t), pose});
  }
  const Pose2 zero_at_point = Pose2{point.x, point.y, 0.0}.inverse();
  for (const StampedPose2& r : robot) {
    truth.push_back({r.utime, zero_at_point.compose(r.pose.compose({point.x, point.y, 0.0}))});
    truth.back().pose.theta = r.pose.theta;
  }
  const std::optional<Point2> found = estimate_tracked_point(truth, robot);
  ASSERT_TRUE(found);
  EXPECT_NEAR(found->x, point.x, 1e-6);
  EXPECT_NEAR(found->y, point.y, 1e-6);
  EXPECT_GT(compare_trajectories(robot, truth).rms_distance_m, 0.02);
  TrajectoryCompareOptions o;
  o.truth_tracked_point = *found;
  o.alignment = TrajectoryAlignment::kFirstPose;
  EXPECT_NEAR(compare_trajectories(robot, truth, o).rms_distance_m, 0.0, 1e-6);
  EXPECT_FALSE(estimate_tracked_point(truth, std::vector<StampedPose2>{}));
}

TEST(TrajectoryErrors, DriftIsTheLargestDistanceFromTheStart) {
  EXPECT_NEAR(max_drift_m({{0, {1, 1, 0}}, {1, {1.003, 1.004, 0}}, {2, {1, 1.001, 0}}}), 0.005, 1e-12);
}

TEST(TrajectoryErrors, BestFitAlignmentRemovesARotatedFrame) {
  const Pose2 frame{0.04, -0.03, 0.05};  // the truth's frame seen from the estimate's
  std::vector<StampedPose2> est, truth;
  for (int i = 0; i <= 40; ++i) {
    const Pose2 p{std::cos(0.15 * i), std::sin(0.2 * i), 0.1 * i};
    est.push_back({i * 10000, p});
    truth.push_back({i * 10000, frame.inverse().compose(p)});
  }
  est[0].pose.x += 0.05;  // a poor first estimate spoils first-pose alignment, not the best fit
  EXPECT_GT(compare_trajectories(est, truth, {0.1, TrajectoryAlignment::kFirstPose, {}}).rms_distance_m, 0.02);
  const TrajectoryErrors fit = compare_trajectories(est, truth, {0.1, TrajectoryAlignment::kBestFit, {}});
  EXPECT_LT(fit.rms_distance_m, 0.05 / std::sqrt(41.0) + 1e-3);
  const std::optional<Pose2> found = truth_alignment(est, truth, {0.1, TrajectoryAlignment::kBestFit, {}});
  ASSERT_TRUE(found);
  EXPECT_NEAR(found->theta, frame.theta, 2e-3);
}

}  // namespace
}  // namespace botlab::evaluation
