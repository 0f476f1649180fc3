// The scan matcher on synthetic scans cast in synthetic maps: it recovers a known offset, its
// covariance shrinks with structure, and a featureless corridor is reported as degenerate along
// the corridor.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/slam/scan_matcher.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {
namespace {

constexpr double kCell = 0.05;

// A map of `width_m` x `height_m` with the lower-left corner at `origin`, every cell free.
OccupancyGrid free_map(double width_m, double height_m, Point2 origin) {
  OccupancyGrid map(static_cast<int>(std::lround(width_m / kCell)), static_cast<int>(std::lround(height_m / kCell)),
                    kCell, origin);
  for (auto& c : map.mutable_cells()) c = -50;
  return map;
}

void fill_box(OccupancyGrid& map, Point2 lo, Point2 hi) {
  const CellIndex a = map.world_to_cell(lo), b = map.world_to_cell(hi);
  for (int y = a.y; y <= b.y; ++y) {
    for (int x = a.x; x <= b.x; ++x) map.set_log_odds({x, y}, 100);
  }
}

// A rectangular room with walls one cell thick and two boxes inside (structure in x and y).
OccupancyGrid room_with_boxes() {
  OccupancyGrid map = free_map(10.0, 8.0, {-5.0, -4.0});
  fill_box(map, {-4.5, -3.5}, {4.5, -3.45});
  fill_box(map, {-4.5, 3.45}, {4.5, 3.5});
  fill_box(map, {-4.5, -3.5}, {-4.45, 3.5});
  fill_box(map, {4.45, -3.5}, {4.5, 3.5});
  fill_box(map, {1.0, 1.0}, {1.6, 1.5});
  fill_box(map, {-2.5, -2.0}, {-2.0, -1.2});
  return map;
}

// A corridor 2 m wide and 60 m long: its ends are beyond the scan's reach.
OccupancyGrid corridor() {
  OccupancyGrid map = free_map(60.0, 4.0, {-30.0, -2.0});
  fill_box(map, {-30.0, -1.0}, {30.0, -0.95});
  fill_box(map, {-30.0, 0.95}, {30.0, 1.0});
  return map;
}

// Endpoints, in the robot frame, of `rays` rays over 360 degrees cast from `pose` to the first
// occupied cell within `max_range_m` (marched in 5 mm steps).
std::vector<Point2> cast_scan(const OccupancyGrid& map, const Pose2& pose, int rays, double max_range_m) {
  std::vector<Point2> endpoints;
  for (int i = 0; i < rays; ++i) {
    const double a = 2.0 * kPi * i / rays;
    for (double r = 0.1; r <= max_range_m; r += 0.005) {
      const Point2 local{r * std::cos(a), r * std::sin(a)};
      if (map.log_odds(map.world_to_cell(pose.transform(local))) > 0) {
        endpoints.push_back(local);
        break;
      }
    }
  }
  return endpoints;
}

LikelihoodField field_of(const OccupancyGrid& map) {
  LikelihoodField field;
  field.rebuild(map);
  return field;
}

TEST(ScanMatcher, RecoversAKnownOffsetInARoom) {
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{0.3, -0.4, 0.2};
  const std::vector<Point2> scan = cast_scan(map, truth, 360, 8.0);
  ASSERT_GT(scan.size(), 300u);
  const ScanMatcher matcher;
  const Pose2 guess{truth.x + 0.12, truth.y - 0.09, truth.theta + 0.04};
  const ScanMatchResult r = matcher.match(field, scan, guess, {0.2, 0.08});
  EXPECT_TRUE(r.usable);
  EXPECT_FALSE(r.degenerate);
  EXPECT_LT(distance(r.pose, truth), 0.01) << r.pose.x << " " << r.pose.y;
  EXPECT_LT(std::abs(angle_diff(r.pose.theta, truth.theta)), 0.003);
  EXPECT_GT(r.inlier_fraction(), 0.95);
  // The search alone lands within a cell and a heading step of the truth.
  EXPECT_LT(distance(r.search_pose, truth), 1.5 * kCell);
  // The covariance is a small positive-definite matrix.
  EXPECT_GT(r.covariance.determinant(), 0.0);
  EXPECT_LT(std::sqrt(r.covariance(0, 0)), 0.02);
  EXPECT_LT(std::sqrt(r.covariance(2, 2)), 0.01);
}

TEST(ScanMatcher, AWideWindowIsSearchedCoarseToFine) {
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{-1.0, 1.2, -0.6};
  const std::vector<Point2> scan = cast_scan(map, truth, 360, 8.0);
  const ScanMatcher matcher;
  const Pose2 guess{truth.x - 0.35, truth.y + 0.3, truth.theta + 0.15};
  const ScanMatchResult r = matcher.match(field, scan, guess, {0.5, 0.25});
  EXPECT_LT(distance(r.pose, truth), 0.01);
  EXPECT_LT(std::abs(angle_diff(r.pose.theta, truth.theta)), 0.003);
  EXPECT_LT(r.candidates, 50000u);  // not the full fine lattice (over 2 million poses)
}

TEST(ScanMatcher, RefinementAloneConvergesFromWithinACell) {
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{0.5, 0.5, 1.0};
  const std::vector<Point2> scan = cast_scan(map, truth, 180, 8.0);
  const ScanMatcher matcher;
  const ScanMatchResult r = matcher.refine(field, scan, {truth.x + 0.03, truth.y + 0.02, truth.theta - 0.01});
  EXPECT_LT(distance(r.pose, truth), 0.01);
  EXPECT_EQ(r.candidates, 0u);
}

TEST(ScanMatcher, CovarianceShrinksWithStructure) {
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{0.0, 0.0, 0.0};
  const ScanMatcher matcher;
  // The same room seen with all its walls and boxes, and with only the rays of a 60-degree cone
  // (one wall and the corner of a box).
  const std::vector<Point2> full = cast_scan(map, truth, 360, 8.0);
  std::vector<Point2> cone;
  for (const Point2& p : full) {
    if (std::abs(std::atan2(p.y, p.x)) < kPi / 6) cone.push_back(p);
  }
  ASSERT_GE(cone.size(), 40u);
  const ScanMatchResult a = matcher.refine(field, full, truth);
  const ScanMatchResult b = matcher.refine(field, cone, truth);
  EXPECT_LT(a.covariance.trace(), b.covariance.trace());
  EXPECT_LT(a.covariance(1, 1), b.covariance(1, 1));
}

TEST(ScanMatcher, AFeaturelessCorridorIsDegenerateAlongItsAxis) {
  const OccupancyGrid map = corridor();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{0.0, 0.1, 0.05};
  const std::vector<Point2> scan = cast_scan(map, truth, 360, 8.0);
  const ScanMatcher matcher;
  const ScanMatchResult r = matcher.refine(field, scan, truth);
  EXPECT_TRUE(r.degenerate);
  EXPECT_GT(std::abs(r.weak_direction.x), 0.99);  // along the corridor (x)
  EXPECT_GT(r.covariance(0, 0), 100.0 * r.covariance(1, 1));
  // Across the corridor and in heading the match still holds.
  EXPECT_LT(std::abs(r.pose.y - truth.y), 0.01);
  EXPECT_LT(std::abs(angle_diff(r.pose.theta, truth.theta)), 0.005);
  // The room is not degenerate.
  const OccupancyGrid room = room_with_boxes();
  const LikelihoodField room_field = field_of(room);
  EXPECT_FALSE(matcher.refine(room_field, cast_scan(room, truth, 360, 8.0), truth).degenerate);
}

TEST(ScanMatcher, TooFewEndpointsOrAnEmptyFieldIsNotUsable) {
  const ScanMatcher matcher;
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 guess{0.1, 0.2, 0.3};
  const ScanMatchResult few = matcher.match(field, {{1.0, 0.0}, {0.0, 1.0}}, guess);
  EXPECT_FALSE(few.usable);
  EXPECT_DOUBLE_EQ(few.pose.x, guess.x);
  const LikelihoodField empty;
  const ScanMatchResult none = matcher.match(empty, cast_scan(map, guess, 90, 8.0), guess);
  EXPECT_FALSE(none.usable);
}

TEST(ScanMatcher, EndpointsOffTheMapAreOutliersNotAttractors) {
  // A scan whose half lies in a part of the world the map has not seen yet still matches on the
  // other half, and the unseen half does not count as inliers.
  const OccupancyGrid map = room_with_boxes();
  const LikelihoodField field = field_of(map);
  const Pose2 truth{0.2, 0.1, 0.0};
  std::vector<Point2> scan = cast_scan(map, truth, 360, 8.0);
  const std::size_t seen = scan.size();
  for (int i = 0; i < 150; ++i) scan.push_back({20.0 + 0.05 * i, 3.0});  // off the map
  const ScanMatcher matcher;
  const ScanMatchResult r = matcher.match(field, scan, {truth.x + 0.05, truth.y - 0.05, 0.02}, {0.15, 0.05});
  EXPECT_LT(distance(r.pose, truth), 0.01);
  EXPECT_LE(r.inliers, seen);
}

TEST(ScanMatcherOptions, RejectsBadValues) {
  ScanMatcherOptions o;
  o.min_window_xy_m = 2.0;  // above the maximum
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.correlation_inflation = 0.5;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.min_inlier_fraction = 1.5;
  EXPECT_THROW(ScanMatcher{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam

// ---- The field's tile updates, the map's growth, the scan period, the proposal ----

#include "botlab/slam/improved_proposal.hpp"
#include "botlab/slam/lidar_scan.hpp"
#include "botlab/common/random.hpp"

namespace botlab::slam {
namespace {

// Every sample of two fields' scored tables, compared through their public lookups at every
// cell centre and cell corner.
void expect_same_field(const LikelihoodField& a, const LikelihoodField& b, const OccupancyGrid& map) {
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const Point2 c = map.cell_center({x, y});
      ASSERT_EQ(a.log_likelihood_at(c), b.log_likelihood_at(c)) << x << "," << y;
      ASSERT_EQ(a.interpolated_distance_m(c), b.interpolated_distance_m(c)) << x << "," << y;
      const Point2 corner{c.x - 0.5 * map.meters_per_cell(), c.y - 0.5 * map.meters_per_cell()};
      ASSERT_EQ(a.log_likelihood_at(corner), b.log_likelihood_at(corner)) << x << "," << y;
    }
  }
}

TEST(LikelihoodFieldUpdate, EqualsTheFullRecomputationAfterRandomEdits) {
  Rng rng(7);
  OccupancyGrid map(230, 170, 0.05, {-3.0, -4.0});  // not a multiple of the tile size
  for (auto& c : map.mutable_cells()) c = rng.uniform01() < 0.03 ? 40 : -20;
  LikelihoodField incremental;
  incremental.rebuild(map);
  for (int round = 0; round < 30; ++round) {
    // A few clustered edits (a scan's new wall) and a few scattered ones, both ways.
    std::vector<CellIndex> changed;
    const int cx = static_cast<int>(rng.below(230)), cy = static_cast<int>(rng.below(170));
    for (int k = 0; k < 25; ++k) {
      const CellIndex c{cx + static_cast<int>(rng.below(21)) - 10, cy + static_cast<int>(rng.below(21)) - 10};
      if (!map.contains(c)) continue;
      const CellOdds before = map.log_odds(c);
      map.set_log_odds(c, before > 0 ? -5 : 60);
      changed.push_back(c);
    }
    const CellIndex far{static_cast<int>(rng.below(230)), static_cast<int>(rng.below(170))};
    map.set_log_odds(far, map.log_odds(far) > 0 ? -1 : 1);
    changed.push_back(far);
    EXPECT_EQ(incremental.update(map, changed), LikelihoodField::Update::kTiles);  // not rebuilt
    LikelihoodField full;
    full.rebuild(map);
    expect_same_field(incremental, full, map);
  }
}

TEST(LikelihoodFieldUpdate, RemovingTheLastObstacleOfARegionClearsIt) {
  OccupancyGrid map(100, 100, 0.05, {0.0, 0.0});
  map.set_log_odds({50, 50}, 100);
  LikelihoodField field;
  field.rebuild(map);
  EXPECT_NEAR(field.interpolated_distance_m(map.cell_center({50, 50})), 0.0, 1e-9);
  map.set_log_odds({50, 50}, -10);
  field.update(map, {{50, 50}});
  LikelihoodField full;
  full.rebuild(map);
  expect_same_field(field, full, map);
  EXPECT_DOUBLE_EQ(field.interpolated_distance_m(map.cell_center({50, 50})), SensorModelOptions{}.max_distance_m);
}

TEST(LikelihoodFieldUpdate, AGrownMapIsRebuilt) {
  OccupancyGrid map = room_with_boxes();
  LikelihoodField field;
  field.rebuild(map);
  ASSERT_TRUE(map.grow_to_contain({-8.0, -4.0}, {5.0, 4.0}, 1.0, 20000));
  EXPECT_EQ(field.update(map, {}), LikelihoodField::Update::kRebuilt);
  LikelihoodField full;
  full.rebuild(map);
  expect_same_field(field, full, map);
}

TEST(OccupancyGridGrowth, KeepsEveryCellWhereItIsInTheWorld) {
  OccupancyGrid map(40, 30, 0.05, {-1.0, -0.75});
  map.set_log_odds({0, 0}, 11);
  map.set_log_odds({39, 29}, -12);
  const Point2 a = map.cell_center({0, 0}), b = map.cell_center({39, 29});
  EXPECT_FALSE(map.grow_to_contain({-0.5, -0.5}, {0.5, 0.5}, 0.1, 1000));  // inside already
  const auto growth = map.grow_to_contain({-3.0, -0.5}, {0.5, 2.0}, 0.5, 1000);
  ASSERT_TRUE(growth);
  EXPECT_EQ(map.log_odds(map.world_to_cell(a)), 11);
  EXPECT_EQ(map.log_odds(map.world_to_cell(b)), -12);
  EXPECT_EQ(map.log_odds({growth->shift_x, growth->shift_y}), 11);
  EXPECT_TRUE(map.contains(map.world_to_cell({-3.49, 2.49})));
  EXPECT_LE(map.origin().x, -3.5 + 1e-9);
  // Every new cell is unknown.
  std::size_t known = 0;
  for (CellOdds c : map.cells()) known += c != 0;
  EXPECT_EQ(known, 2u);
  // A cap on the side length stops the growth there.
  OccupancyGrid capped(40, 30, 0.05, {0.0, 0.0});
  ASSERT_TRUE(capped.grow_to_contain({0.0, 0.0}, {100.0, 1.0}, 0.0, 100));
  EXPECT_EQ(capped.width(), 100);
  EXPECT_FALSE(capped.contains(capped.world_to_cell({100.0, 1.0})));
  // Non-finite corners change nothing.
  EXPECT_FALSE(capped.grow_to_contain({std::nan(""), 0.0}, {1.0, 1.0}, 0.0, 1000));
}

TEST(ScanPeriodEstimator, SteadyRateGivesItsPeriodAndIrregularArrivalsNone) {
  ScanPeriodEstimator steady;
  for (int i = 0; i < 5; ++i) steady.add_scan(1'000'000 + i * 200'000 + (i % 2) * 3'000);
  ASSERT_TRUE(steady.decided());
  ASSERT_TRUE(steady.steady_period_us());
  EXPECT_NEAR(static_cast<double>(*steady.steady_period_us()), 200'000.0, 3'100.0);
  // A dropped scan (one gap of two periods) does not make the rate irregular or the period long.
  steady.add_scan(1'000'000 + 6 * 200'000);
  EXPECT_NEAR(static_cast<double>(*steady.steady_period_us()), 200'000.0, 3'100.0);
  // The Radish aces log: scans 0.8 to 7 s apart.
  ScanPeriodEstimator sparse;
  TimestampUs t = 0;
  for (double gap_s : {2.2, 0.8, 7.0, 1.4, 3.3, 2.0}) sparse.add_scan(t += seconds_to_us(gap_s));
  EXPECT_TRUE(sparse.decided());
  EXPECT_FALSE(sparse.steady_period_us());
  // Scans 2.2 s apart at a steady rate are still a selection of scans: no sweep lasts that long.
  ScanPeriodEstimator decimated;
  for (int i = 0; i < 8; ++i) decimated.add_scan(i * 2'200'000);
  EXPECT_FALSE(decimated.steady_period_us());
  ScanPeriodEstimator young;
  young.add_scan(0);
  young.add_scan(100'000);
  EXPECT_FALSE(young.decided());
}

TEST(AutoRayTiming, NeverSpreadsOverAGapOfSeconds) {
  LidarScan scan;
  scan.utime = 10'000'000;
  scan.ranges_m.assign(180, 2.0f);
  for (int i = 0; i < 180; ++i) scan.angles_rad.push_back(static_cast<float>(2.0 * kPi * (179 - i) / 180.0));
  scan.ray_times_us.assign(180, scan.utime);  // every ray at the scan instant
  RayTimingOptions options;
  LidarScan irregular = scan;
  EXPECT_EQ(apply_auto_ray_timing(irregular, options, std::nullopt), RayTimingChoice::kLoggedIrregular);
  EXPECT_EQ(irregular.ray_times_us, scan.ray_times_us);
  LidarScan steady = scan;
  EXPECT_EQ(apply_auto_ray_timing(steady, options, 200'000), RayTimingChoice::kSpread);
  EXPECT_EQ(steady.ray_times_us.front(), scan.utime - 200'000);
  EXPECT_EQ(steady.ray_times_us.back(), scan.utime);
  // Its own gap when that is near the steady period, the steady period otherwise.
  LidarScan own = scan;
  EXPECT_EQ(apply_auto_ray_timing(own, options, 200'000, 150'000), RayTimingChoice::kSpread);
  EXPECT_EQ(own.ray_times_us.front(), scan.utime - 150'000);
  LidarScan long_gap = scan;
  EXPECT_EQ(apply_auto_ray_timing(long_gap, options, 200'000, 2'000'000), RayTimingChoice::kSpread);
  EXPECT_EQ(long_gap.ray_times_us.front(), scan.utime - 200'000);
  // A 180-degree scan (a mirror scanner, the Radish logs) is not a turn of a rotating lidar.
  LidarScan half = scan;
  for (std::size_t i = 0; i < half.angles_rad.size(); ++i) half.angles_rad[i] = static_cast<float>(kPi * i / 179.0);
  EXPECT_EQ(apply_auto_ray_timing(half, options, 200'000, 200'000), RayTimingChoice::kLoggedPartialTurn);
  EXPECT_EQ(half.ray_times_us, scan.ray_times_us);
  // ... also with its angles wrapped into [0, 2 pi), clockwise from 90 degrees through 0 to 270
  // (the freiburg-079 import: their min and max span a whole turn).
  LidarScan wrapped = scan;
  for (std::size_t i = 0; i < wrapped.angles_rad.size(); ++i) {
    wrapped.angles_rad[i] = static_cast<float>(std::fmod(kPi / 2.0 - kPi * i / 179.0 + 2.0 * kPi, 2.0 * kPi));
  }
  EXPECT_NEAR(swept_angle_rad(wrapped), kPi, 1e-4);
  EXPECT_EQ(apply_auto_ray_timing(wrapped, options, 200'000, 200'000), RayTimingChoice::kLoggedPartialTurn);
  EXPECT_EQ(wrapped.ray_times_us, scan.ray_times_us);
  EXPECT_NEAR(swept_angle_rad(scan), 2.0 * kPi * 179.0 / 180.0, 1e-4);  // a full turn stays one
}

// Before the arrival rate is known the logged times are kept and the scan is decided at once;
// after, the steady-period rule applies.
TEST(AutoRayTiming, KeepsLoggedTimesUntilTheRateIsKnown) {
  LidarScan scan;
  scan.utime = 1'000'000;
  scan.ranges_m.assign(180, 2.0f);
  for (int i = 0; i < 180; ++i) scan.angles_rad.push_back(static_cast<float>(2.0 * kPi * (179 - i) / 180.0));
  scan.ray_times_us.assign(180, scan.utime);
  const RayTimingOptions options;
  ScanPeriodEstimator arrivals;
  for (std::size_t k = 0; k <= ScanPeriodEstimator::kMinGaps; ++k) {
    arrivals.add_scan(scan.utime);
    LidarScan s = scan;
    const RayTimingChoice choice = apply_auto_ray_timing(s, options, arrivals, std::optional<TimestampUs>(200'000));
    if (k < ScanPeriodEstimator::kMinGaps) {
      EXPECT_EQ(choice, RayTimingChoice::kLoggedRateUnknown) << k;
      EXPECT_EQ(s.ray_times_us, scan.ray_times_us);
    } else {
      EXPECT_EQ(choice, RayTimingChoice::kSpread);
      EXPECT_EQ(s.ray_times_us.front(), scan.utime - 200'000);
    }
    scan.utime += 200'000;
    scan.ray_times_us.assign(180, scan.utime);
  }
  EXPECT_STREQ(ray_timing_choice_name(RayTimingChoice::kLoggedRateUnknown), "logged-rate-unknown");
}

TEST(ScanMatchedProposal, IsTheProductOfPriorAndMatch) {
  PoseGaussian prior;
  prior.mean = {1.0, 2.0, 0.5};
  prior.covariance = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();
  const Pose2 match{1.2, 1.9, 0.55};
  const Eigen::Matrix3d match_cov = Eigen::Vector3d(0.0004, 0.0004, 0.0001).asDiagonal();
  const ScanMatchedProposal q(prior, match, match_cov);
  // Independent axes: each is the product of two 1-D Gaussians.
  auto product_mean = [](double m1, double v1, double m2, double v2) { return (m1 * v2 + m2 * v1) / (v1 + v2); };
  EXPECT_NEAR(q.proposal().mean.x, product_mean(1.0, 0.04, 1.2, 0.0004), 1e-12);
  EXPECT_NEAR(q.proposal().mean.y, product_mean(2.0, 0.04, 1.9, 0.0004), 1e-12);
  EXPECT_NEAR(q.proposal().mean.theta, product_mean(0.5, 0.01, 0.55, 0.0001), 1e-12);
  EXPECT_NEAR(q.proposal().covariance(0, 0), 0.04 * 0.0004 / 0.0404, 1e-15);
  // The prior's mean goes to the proposal's, a prior 1-sigma point to a proposal 1-sigma point.
  const Pose2 at_mean = q.move(prior.mean);
  EXPECT_NEAR(at_mean.x, q.proposal().mean.x, 1e-12);
  const Pose2 one_sigma = q.move({prior.mean.x + 0.2, prior.mean.y, prior.mean.theta});
  EXPECT_NEAR(one_sigma.x - q.proposal().mean.x, std::sqrt(q.proposal().covariance(0, 0)), 1e-12);
  // The weight correction is log prior - log proposal up to a constant.
  const Pose2 a = q.move({1.1, 2.05, 0.52}), b = q.move({0.9, 1.95, 0.47});
  auto log_n = [](const Pose2& p, const PoseGaussian& g) {
    const Eigen::Vector3d d(p.x - g.mean.x, p.y - g.mean.y, angle_diff(p.theta, g.mean.theta));
    return -0.5 * d.dot(g.covariance.inverse() * d);
  };
  EXPECT_NEAR(q.log_weight_correction(a) - q.log_weight_correction(b),
              (log_n(a, prior) - log_n(a, q.proposal())) - (log_n(b, prior) - log_n(b, q.proposal())), 1e-9);
  // A singular covariance is refused.
  EXPECT_THROW(ScanMatchedProposal(prior, match, Eigen::Matrix3d::Zero()), std::invalid_argument);
}

TEST(ScanMatchedProposal, HeadingsAcrossPiAreHandledTheShortWay) {
  PoseGaussian prior;
  prior.mean = {0.0, 0.0, kPi - 0.01};
  prior.covariance = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
  const ScanMatchedProposal q(prior, {0.0, 0.0, -kPi + 0.01}, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
  EXPECT_NEAR(std::abs(q.proposal().mean.theta), kPi, 1e-9);
}

TEST(ParticleMoments, WeightedMeanAndCovarianceWithFloors) {
  std::vector<Particle> ps(2);
  ps[0].pose = {0.0, 0.0, kPi - 0.1};
  ps[1].pose = {2.0, 0.0, -kPi + 0.1};
  ps[0].weight = ps[1].weight = 0.5;
  const PoseGaussian g = particle_moments(ps, 0.001, 0.001);
  EXPECT_NEAR(g.mean.x, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(g.mean.theta), kPi, 1e-9);
  EXPECT_NEAR(g.covariance(0, 0), 1.0 + 1e-6, 1e-12);
  EXPECT_NEAR(g.covariance(2, 2), 0.01 + 1e-6, 1e-9);
}

}  // namespace
}  // namespace botlab::slam

// ---- Full SLAM with the scan-matched proposal on sparse scans ----

#include "botlab/slam/slam_core.hpp"

namespace botlab::slam {
namespace {

// A counter-clockwise 360-ray scan cast in `map` from `pose`, every ray at the scan instant
// (as the Radish logs give them); 0 for no return within 8 m.
LidarScan instant_scan(const OccupancyGrid& map, const Pose2& pose, TimestampUs utime) {
  LidarScan scan;
  scan.utime = utime;
  scan.convention = AngleConvention::kCounterClockwise;
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * kPi * i / 360.0;
    float range = 0.0f;
    for (double r = 0.1; r <= 8.0; r += 0.005) {
      if (map.log_odds(map.world_to_cell(pose.transform({r * std::cos(a), r * std::sin(a)}))) > 0) {
        range = static_cast<float>(r);
        break;
      }
    }
    scan.ranges_m.push_back(range);
    scan.angles_rad.push_back(static_cast<float>(a));
    scan.ray_times_us.push_back(utime);
  }
  return scan;
}

// RMS position error of full SLAM over a loop in the room with boxes, one scan every 0.4 m and
// 8 degrees, the odometry 5 % long and turning 0.05 rad per metre too much.
double sparse_loop_rms(bool matching) {
  const OccupancyGrid world = room_with_boxes();
  SlamOptions o;
  o.matching.enabled = matching;
  o.scan.max_range_m = 8.0;
  o.filter.num_particles = 200;
  o.ray_timing.mode = RayTimingOptions::Mode::kLogged;
  SlamCore core(o);
  std::vector<Pose2> truth;
  Pose2 p{0.0, -2.0, 0.0};
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 8; ++k) {
      truth.push_back(p);
      p = p.compose({0.4, 0.0, k == 7 ? kPi / 2 : 0.0});
    }
  }
  truth.push_back(p);
  Pose2 odom;
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      const Pose2 step = truth[i - 1].between(truth[i]);
      const double trans = std::hypot(step.x, step.y);
      odom = odom.compose({step.x * 1.05, step.y * 1.05, step.theta * 1.05 + 0.05 * trans});
    }
    const TimestampUs t = static_cast<TimestampUs>(i) * 1'000'000;
    // The map frame is the first pose: compare in it.
    const Pose2 truth_in_map = truth[0].inverse().compose(truth[i]);
    std::vector<ScanOutcome> out = core.add_odometry({t, odom});
    auto more = core.add_scan(instant_scan(world, truth[i], t));
    out.insert(out.end(), more.begin(), more.end());
    for (const ScanOutcome& s : out) {
      const Pose2 expected = truth[0].inverse().compose(truth[static_cast<std::size_t>(s.utime / 1'000'000)]);
      sum_sq += std::pow(distance(s.pose, expected), 2);
      ++n;
    }
    (void)truth_in_map;
  }
  for (const ScanOutcome& s : core.finish()) {
    const Pose2 expected = truth[0].inverse().compose(truth[static_cast<std::size_t>(s.utime / 1'000'000)]);
    sum_sq += std::pow(distance(s.pose, expected), 2);
    ++n;
  }
  EXPECT_EQ(n, truth.size());
  if (matching) {
    EXPECT_GE(core.counters().scan_matches_used, truth.size() - 2);
  } else {
    EXPECT_EQ(core.counters().scan_matches, 0u);
  }
  return std::sqrt(sum_sq / static_cast<double>(std::max<std::size_t>(n, 1)));
}

TEST(SlamCoreScanMatching, FollowsSparseScansThatTheOdometryProposalLoses) {
  const double with = sparse_loop_rms(true);
  const double without = sparse_loop_rms(false);
  // Measured 0.031 m with matching on observed territory only (the default), 0.029 m without that
  // rule, 0.28 m without matching.
  EXPECT_LT(with, 0.035);
  EXPECT_GT(without, 3.0 * with);
}

TEST(EndpointsOnObservedCells, KeepsThoseNearObservedCellsAndAllWhenTooFewRemain) {
  // A 4 m x 4 m map at 0.05 m, observed (free) only where x < 2 m.
  OccupancyGrid map(80, 80, 0.05, {0.0, 0.0});
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 40; ++x) map.set_log_odds({x, y}, CellOdds{-3});
  }
  std::vector<Point2> endpoints;
  for (int k = 0; k < 30; ++k) endpoints.push_back({0.1 * k + 0.025, 0.0});  // 0.025 .. 2.925 m ahead
  const Pose2 pose{0.0, 1.0, 0.0};
  const std::vector<Point2> kept = endpoints_on_observed_cells(map, endpoints, pose, 0, 5);
  ASSERT_EQ(kept.size(), 20u);  // x < 2.0 m
  for (const Point2& p : kept) EXPECT_LT(p.x, 2.0);
  // One cell of slack takes in the endpoint just past the boundary (x = 2.025 m, cell 40).
  EXPECT_EQ(endpoints_on_observed_cells(map, endpoints, pose, 1, 5).size(), 21u);
  // The pose moves the test: 1 m further on, only the first 10 land on observed cells.
  EXPECT_EQ(endpoints_on_observed_cells(map, endpoints, {1.0, 1.0, 0.0}, 0, 5).size(), 10u);
  // Fewer than min_kept observed: the scan is used whole.
  EXPECT_EQ(endpoints_on_observed_cells(map, endpoints, {1.0, 1.0, 0.0}, 0, 11).size(), endpoints.size());
  // Nothing observed at all (an empty map): whole.
  EXPECT_EQ(endpoints_on_observed_cells(OccupancyGrid(80, 80, 0.05, {0.0, 0.0}), endpoints, pose, 1, 5).size(),
            endpoints.size());
}

TEST(SlamCoreGrowth, TheMapGrowsAsTheRobotLeavesIt) {
  // A 60 m corridor with cross walls every 5 m, the default 10 m x 10 m map, the robot driving
  // 25 m along it: the map grows to cover every scan.
  OccupancyGrid world = corridor();
  for (double x = -25.0; x <= 25.0; x += 5.0) fill_box(world, {x, 0.5}, {x + 0.1, 0.95});
  SlamOptions o;
  o.scan.max_range_m = 8.0;
  o.filter.num_particles = 100;
  o.ray_timing.mode = RayTimingOptions::Mode::kLogged;
  SlamCore core(o);
  Pose2 last;
  for (int i = 0; i <= 50; ++i) {
    const Pose2 truth{-12.5 + 0.5 * i, 0.0, 0.0};
    const TimestampUs t = static_cast<TimestampUs>(i) * 500'000;
    core.add_odometry({t, {0.5 * i, 0.0, 0.0}});
    for (const ScanOutcome& s : core.add_scan(instant_scan(world, truth, t))) last = s.pose;
  }
  for (const ScanOutcome& s : core.finish()) last = s.pose;
  EXPECT_LT(distance(last, {25.0, 0.0, 0.0}), 0.15) << last.x << " " << last.y;  // 0.6 % of the way
  EXPECT_GT(core.counters().map_growths, 0u);
  EXPECT_EQ(core.counters().scans_beyond_map, 0u);
  EXPECT_GT(core.map().width() * core.map().meters_per_cell(), 33.0);
  // The far cross wall (world x 20, 32.5 m from the start) is in the map, within 0.2 m.
  int occupied = 0;
  for (double x = 32.3; x <= 32.8; x += 0.05) {
    for (double y = 0.45; y <= 1.0; y += 0.05) occupied += core.map().log_odds(core.map().world_to_cell({x, y})) > 0;
  }
  EXPECT_GT(occupied, 0);
}

}  // namespace
}  // namespace botlab::slam
