// The map drawn from the truth's poses (truth_map.hpp), registered by the absolute trajectory
// error's best fit, against a map drawn from an estimate: the same trajectory moved rigidly
// agrees (after registration, not without), a trajectory with a wrong segment agrees less.
#include "botlab/evaluation/truth_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "botlab/evaluation/trajectory_metrics.hpp"
#include "tests/support/segment_world.hpp"

namespace botlab::evaluation {
namespace {

using test::Segment;

// A 6 m x 4 m room with an L-shaped wall and a pillar (so that every rigid motion shows), in the
// truth's frame.
const std::vector<Segment> kWalls{{{-3.0, -2.0}, {3.0, -2.0}}, {{3.0, -2.0}, {3.0, 2.0}},  {{3.0, 2.0}, {-3.0, 2.0}},
                                  {{-3.0, 2.0}, {-3.0, -2.0}}, {{-1.0, 2.0}, {-1.0, 0.6}}, {{-1.0, 0.6}, {0.2, 0.6}},
                                  {{1.5, -0.9}, {1.9, -0.9}},  {{1.9, -0.9}, {1.9, -0.5}}, {{1.9, -0.5}, {1.5, -0.5}},
                                  {{1.5, -0.5}, {1.5, -0.9}}};

double cast(Point2 o, double angle) { return test::cast_ray(kWalls, o, angle); }

const Pose2 kLidar{0.05, 0.0, 0.1};  // the lidar in the robot frame

// The robot's truth: an oval loop around the room, scan k at k x 0.2 s.
constexpr int kScans = 120;
Pose2 truth_at(int k) {
  const double s = 2 * kPi * k / kScans;
  return {2.0 * std::cos(s), -0.6 + 0.8 * std::sin(s), s + kPi / 2};
}

// A counter-clockwise scan of 360 rays seen from the truth pose.
slam::LidarScan scan_at(int k) {
  slam::LidarScan scan;
  scan.utime = seconds_to_us(0.2 * k);
  scan.convention = slam::AngleConvention::kCounterClockwise;
  const Pose2 sensor = truth_at(k).compose(kLidar);
  for (int i = 0; i < 360; ++i) {
    const double a = 2 * kPi * i / 360;
    scan.angles_rad.push_back(static_cast<float>(a));
    scan.ranges_m.push_back(static_cast<float>(cast({sensor.x, sensor.y}, sensor.theta + a)));
    scan.ray_times_us.push_back(scan.utime);
  }
  return scan;
}

TruthMapOptions options() {
  TruthMapOptions o;
  o.scan.max_range_m = 10.0;
  o.lidar_pose = kLidar;
  return o;
}

// The estimate's map, as SLAM draws it: each scan from its estimated pose with the mapper.
OccupancyGrid estimate_map(const std::vector<Pose2>& estimate) {
  OccupancyGrid map(240, 240, 0.05, {-6.0, -6.0});
  slam::OccupancyMapper mapper(options().mapper);
  for (int k = 0; k < kScans; ++k) {
    const Pose2 sensor = estimate[static_cast<std::size_t>(k)].compose(kLidar);
    mapper.update(map, slam::project_scan(scan_at(k), options().scan, [&](TimestampUs) { return sensor; }).rays);
  }
  return map;
}

// The estimate against the truth at the scan times; the best-fit motion.
Pose2 best_fit(const std::vector<Pose2>& estimate) {
  std::vector<PoseResidual> compared;
  for (int k = 0; k < kScans; ++k)
    compared.push_back({seconds_to_us(0.2 * k), estimate[static_cast<std::size_t>(k)], truth_at(k)});
  const AbsoluteTrajectoryError ate = absolute_trajectory_error(compared);
  EXPECT_TRUE(ate.enough_poses());
  return ate.truth_to_estimate;
}

MapAgreement against_truth_map(const OccupancyGrid& map, const Pose2& truth_to_estimate) {
  TruthMap truth(map, truth_to_estimate, options());
  for (int k = 0; k < kScans; ++k) truth.add_scan(scan_at(k), truth_at(k));
  EXPECT_EQ(truth.scans(), static_cast<std::size_t>(kScans));
  EXPECT_EQ(truth.map().width(), map.width());
  EXPECT_EQ(truth.map().origin().x, map.origin().x);
  return agreement_with_truth_map(map, truth);
}

const Pose2 kFrame{1.3, -0.7, 0.4};  // the estimate's frame seen from the truth's

TEST(TruthMap, ARigidlyMovedTrajectoryAgreesAfterRegistrationAndNotBefore) {
  std::vector<Pose2> estimate;
  for (int k = 0; k < kScans; ++k) estimate.push_back(kFrame.compose(truth_at(k)));
  const OccupancyGrid map = estimate_map(estimate);
  const Pose2 fit = best_fit(estimate);
  EXPECT_NEAR(fit.x, kFrame.x, 1e-6);
  EXPECT_NEAR(fit.y, kFrame.y, 1e-6);
  EXPECT_NEAR(fit.theta, kFrame.theta, 1e-6);

  const MapAgreement registered = against_truth_map(map, fit);
  EXPECT_GT(registered.known_in_both, 5000u);
  EXPECT_GE(registered.agreement(), 0.999);
  EXPECT_GE(registered.occupied_agreement(), 0.99);

  const MapAgreement unregistered = against_truth_map(map, Pose2{});
  // Free space overlaps in any frame, so the agreement drops less than the walls' (0.90 and 0.04
  // when this was written).
  EXPECT_LT(unregistered.agreement(), 0.95);
  EXPECT_LT(unregistered.occupied_agreement(), 0.2);
}

TEST(TruthMap, AWrongSegmentOfPosesAgreesLess) {
  std::vector<Pose2> estimate;
  const Pose2 error{0.25, -0.15, 0.08};  // scans 40..59 placed wrongly (a bad match)
  for (int k = 0; k < kScans; ++k) {
    const Pose2 right = kFrame.compose(truth_at(k));
    estimate.push_back(k >= 40 && k < 60 ? right.compose(error) : right);
  }
  const OccupancyGrid map = estimate_map(estimate);
  const MapAgreement m = against_truth_map(map, best_fit(estimate));
  EXPECT_LT(m.agreement(), 0.98);  // 0.95 and 0.34 when this was written
  EXPECT_LT(m.occupied_agreement(), 0.8);
  EXPECT_GT(m.agreement(), 0.5);  // most of the map is still right
}

TEST(TruthMap, RefusesBadScansAndBadOptions) {
  const OccupancyGrid map(10, 10, 0.05);
  TruthMap truth(map, Pose2{}, options());
  slam::LidarScan bad = scan_at(0);
  bad.ray_times_us.pop_back();
  EXPECT_THROW(truth.add_scan(bad, Pose2{}), std::invalid_argument);
  EXPECT_EQ(truth.scans(), 0u);
  TruthMapOptions o = options();
  o.scan.max_range_m = o.scan.min_range_m;
  EXPECT_THROW(TruthMap(map, Pose2{}, o), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::evaluation
