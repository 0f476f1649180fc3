#include "botlab/evaluation/trajectory_metrics.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace botlab::evaluation {
namespace {

// A truth that drives a wavy path at 10 Hz, and the compared estimates made from it.
std::vector<Pose2> wavy_truth(int n) {
  std::vector<Pose2> out;
  Pose2 p;
  for (int i = 0; i < n; ++i) {
    out.push_back(p);
    p = p.compose({0.1, 0.0, 0.2 * std::sin(0.3 * i)}).wrapped();
  }
  return out;
}

std::vector<PoseResidual> residuals(const std::vector<Pose2>& estimate, const std::vector<Pose2>& truth) {
  std::vector<PoseResidual> out;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    out.push_back({static_cast<TimestampUs>(i) * 100000, estimate[i], truth[i]});
  }
  return out;
}

TEST(RelativePoseError, IsTheKnownErrorOfEachStep) {
  // Every estimated step is the true step followed by the same small error: the relative
  // motion over one estimate is off by exactly that error.
  const std::vector<Pose2> truth = wavy_truth(50);
  const Pose2 step_error{0.012, -0.005, 0.03};
  std::vector<Pose2> estimate{truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    estimate.push_back(estimate.back().compose(truth[i - 1].between(truth[i])).compose(step_error));
  }
  const RelativePoseError r = relative_pose_error(residuals(estimate, truth), 1);
  ASSERT_TRUE(r.enough_poses());
  EXPECT_EQ(r.step, 1u);
  EXPECT_EQ(r.poses, 50u);
  EXPECT_EQ(r.pairs, 49u);
  EXPECT_NEAR(r.mean_span_s, 0.1, 1e-12);
  const double translation = std::hypot(step_error.x, step_error.y);
  EXPECT_NEAR(r.translation_m.mean, translation, 1e-12);
  EXPECT_NEAR(r.translation_m.rms, translation, 1e-12);
  EXPECT_NEAR(r.translation_m.max, translation, 1e-12);
  EXPECT_NEAR(r.rotation_rad.mean, step_error.theta, 1e-12);
  EXPECT_NEAR(r.rotation_rad.max, step_error.theta, 1e-12);
  // Over more estimates the errors add up, rotation exactly (angles add in the plane).
  const RelativePoseError r10 = relative_pose_error(residuals(estimate, truth), 10);
  EXPECT_EQ(r10.pairs, 40u);
  EXPECT_NEAR(r10.rotation_rad.mean, 10 * step_error.theta, 1e-9);
  EXPECT_GT(r10.translation_m.mean, 5 * translation);
}

TEST(RelativePoseError, IgnoresTheTruthFrameAndIsZeroForAPerfectEstimate) {
  const std::vector<Pose2> truth = wavy_truth(30);
  const Pose2 frame{3.0, -2.0, 2.5};
  std::vector<Pose2> moved;
  for (const Pose2& t : truth) moved.push_back(frame.compose(t));
  for (const std::size_t d : {1u, 7u}) {
    const RelativePoseError r = relative_pose_error(residuals(truth, moved), d);
    EXPECT_NEAR(r.translation_m.max, 0.0, 1e-9) << d;
    EXPECT_NEAR(r.rotation_rad.max, 0.0, 1e-9) << d;
  }
}

TEST(AbsoluteTrajectoryError, ARotatedAndTranslatedCopyScoresZeroAfterAlignment) {
  const std::vector<Pose2> estimate = wavy_truth(40);
  const Pose2 frame{1.5, 0.7, -0.8};  // the truth's frame, seen from the estimate's
  std::vector<Pose2> truth;
  for (const Pose2& e : estimate) truth.push_back(frame.inverse().compose(e));
  const std::vector<PoseResidual> compared = residuals(estimate, truth);
  const AbsoluteTrajectoryError a = absolute_trajectory_error(compared);
  ASSERT_TRUE(a.enough_poses());
  EXPECT_EQ(a.poses, 40u);
  EXPECT_NEAR(a.position_m.rms, 0.0, 1e-9);
  EXPECT_NEAR(a.position_m.max, 0.0, 1e-9);
  EXPECT_NEAR(a.truth_to_estimate.x, frame.x, 1e-9);
  EXPECT_NEAR(a.truth_to_estimate.y, frame.y, 1e-9);
  EXPECT_NEAR(a.truth_to_estimate.theta, frame.theta, 1e-9);
  // Unaligned, the same pairs are far apart.
  double unaligned_max = 0.0;
  for (const PoseResidual& c : compared) unaligned_max = std::max(unaligned_max, distance(c.estimate, c.truth));
  EXPECT_GT(unaligned_max, 1.0);
}

TEST(TrajectoryMetrics, ASingleOutlierShowsInTheMaxAndTwoRelativeMotions) {
  const std::vector<Pose2> truth = wavy_truth(41);
  std::vector<Pose2> estimate = truth;
  const double outlier_m = 0.5;
  estimate[20].y += outlier_m;
  const std::vector<PoseResidual> compared = residuals(estimate, truth);

  const RelativePoseError r = relative_pose_error(compared, 1);
  EXPECT_NEAR(r.translation_m.max, outlier_m, 1e-9);  // into and out of the outlier
  EXPECT_NEAR(r.translation_m.mean, 2 * outlier_m / 40.0, 1e-9);
  EXPECT_NEAR(r.translation_m.rms, std::sqrt(2 * outlier_m * outlier_m / 40.0), 1e-9);
  EXPECT_NEAR(r.rotation_rad.max, 0.0, 1e-9);

  // The best fit moves the truth a little towards the outlier; the outlier keeps most of its error.
  const AbsoluteTrajectoryError a = absolute_trajectory_error(compared);
  EXPECT_GT(a.position_m.max, 0.9 * outlier_m);
  EXPECT_LE(a.position_m.max, outlier_m + 1e-9);
  EXPECT_LT(a.position_m.rms, 1.05 * outlier_m / std::sqrt(41.0));
  EXPECT_LT(a.position_m.mean, a.position_m.rms);
}

TEST(TrajectoryMetrics, TooFewPosesSaySoInsteadOfNaN) {
  const std::vector<Pose2> truth = wavy_truth(5);
  const std::vector<PoseResidual> compared = residuals(truth, truth);
  const TrajectoryMetrics m = trajectory_metrics(compared);  // d = 1 and d = 20
  ASSERT_EQ(m.relative.size(), 2u);
  EXPECT_TRUE(m.relative[0].enough_poses());
  EXPECT_EQ(m.relative[0].step, 1u);
  const RelativePoseError& d20 = m.relative[1];
  EXPECT_EQ(d20.step, 20u);
  EXPECT_FALSE(d20.enough_poses());
  EXPECT_EQ(d20.poses, 5u);
  EXPECT_EQ(d20.pairs, 0u);
  EXPECT_EQ(d20.translation_m.rms, 0.0);
  EXPECT_EQ(d20.mean_span_s, 0.0);
  EXPECT_TRUE(m.absolute.enough_poses());

  const TrajectoryMetrics one = trajectory_metrics({compared.front()});
  EXPECT_FALSE(one.relative[0].enough_poses());
  EXPECT_FALSE(one.absolute.enough_poses());
  EXPECT_EQ(one.absolute.position_m.rms, 0.0);
  const TrajectoryMetrics none = trajectory_metrics({});
  EXPECT_FALSE(none.absolute.enough_poses());
  EXPECT_EQ(none.absolute.poses, 0u);
  EXPECT_THROW(relative_pose_error(compared, 0), std::invalid_argument);
}

TEST(ErrorStatistics, MeanRmsAndMax) {
  const ErrorStatistics s = error_statistics({3.0, 4.0, 0.0});
  EXPECT_NEAR(s.mean, 7.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.rms, std::sqrt(25.0 / 3.0), 1e-12);
  EXPECT_EQ(s.max, 4.0);
  const ErrorStatistics empty = error_statistics({});
  EXPECT_EQ(empty.mean, 0.0);
  EXPECT_EQ(empty.rms, 0.0);
  EXPECT_EQ(empty.max, 0.0);
}

}  // namespace
}  // namespace botlab::evaluation
