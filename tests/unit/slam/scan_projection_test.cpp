#include "botlab/slam/scan_projection.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace botlab::slam {
namespace {

LidarScan scan_of(std::vector<float> ranges, std::vector<float> angles) {
  LidarScan scan;
  scan.utime = 1000;
  scan.ranges_m = std::move(ranges);
  scan.angles_rad = std::move(angles);
  scan.ray_times_us.assign(scan.ranges_m.size(), scan.utime);
  return scan;
}

Pose2 fixed_at_origin(TimestampUs) { return {}; }

TEST(ScanProjection, DropsAndCountsNaNInfShortZeroAndLongRays) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const LidarScan scan = scan_of({1.0f, nan, inf, 0.0f, 0.05f, 7.0f, 2.0f}, std::vector<float>(7, 0.0f));
  const ProjectedScan p = project_scan(scan, {}, fixed_at_origin);
  EXPECT_EQ(p.rays.size(), 2u);
  EXPECT_EQ(p.counts.used, 2u);
  EXPECT_EQ(p.counts.hits, 2u);
  EXPECT_EQ(p.counts.non_finite, 2u);
  EXPECT_EQ(p.counts.no_return, 1u);
  EXPECT_EQ(p.counts.too_short, 1u);
  EXPECT_EQ(p.counts.beyond_max, 1u);
}

TEST(ScanProjection, BeyondMaxRangeBecomesAFreeSpaceRayWhenAsked) {
  ScanFilterOptions options;
  options.clear_beyond_max_range = true;
  const ProjectedScan p = project_scan(scan_of({7.0f}, {0.0f}), options, fixed_at_origin);
  ASSERT_EQ(p.rays.size(), 1u);
  EXPECT_FALSE(p.rays[0].hit);
  EXPECT_NEAR(p.rays[0].end.x, 5.0, 1e-12);
}

TEST(ScanProjection, ClockwiseSensorAnglesPointToTheRight) {
  LidarScan scan = scan_of({1.0f}, {static_cast<float>(kPi / 2)});
  const ProjectedScan cw = project_scan(scan, {}, fixed_at_origin);
  EXPECT_NEAR(cw.rays[0].end.x, 0.0, 1e-6);
  EXPECT_NEAR(cw.rays[0].end.y, -1.0, 1e-6);
  scan.convention = AngleConvention::kCounterClockwise;
  const ProjectedScan ccw = project_scan(scan, {}, fixed_at_origin);
  EXPECT_NEAR(ccw.rays[0].end.y, 1.0, 1e-6);
}

// A scan taken while the robot turns at 2 rad/s in place, 0.2 s per revolution, facing a wall at
// x = 2: rays placed from the pose at their own time land on the wall; placed from the pose at
// the scan's start they do not.
TEST(ScanProjection, MovingScanWhileRotatingLandsWallsWhereTheyAre) {
  constexpr double kTurnRate = 2.0;  // [rad/s]
  const Pose2 start{0.0, 0.0, 0.0};
  const Pose2 end{0.0, 0.0, kTurnRate * 0.2};
  LidarScan scan;
  scan.utime = 0;
  for (int i = 0; i < 41; ++i) {
    const TimestampUs t = i * 5000;  // 0 .. 0.2 s
    const double heading = kTurnRate * us_to_seconds(t);
    const double sensor_angle = -0.6 + 0.03 * i;  // clockwise sensor angle
    const double world_angle = heading - sensor_angle;
    scan.ranges_m.push_back(static_cast<float>(2.0 / std::cos(world_angle)));
    scan.angles_rad.push_back(static_cast<float>(sensor_angle));
    scan.ray_times_us.push_back(t);
  }
  auto moving = [&](TimestampUs t) { return interpolate(start, end, us_to_seconds(t) / 0.2); };
  const ProjectedScan p = project_scan(scan, {}, moving);
  ASSERT_EQ(p.rays.size(), 41u);
  for (const ScanRay& r : p.rays) EXPECT_NEAR(r.end.x, 2.0, 1e-5);

  const ProjectedScan frozen = project_scan(scan, {}, [&](TimestampUs) { return start; });
  double worst = 0.0;
  for (const ScanRay& r : frozen.rays) worst = std::max(worst, std::abs(r.end.x - 2.0));
  EXPECT_GT(worst, 0.2);
}

TEST(ScanProjection, TransformMovesOriginsAndEnds) {
  const ProjectedScan p = project_scan(scan_of({1.0f}, {0.0f}), {}, fixed_at_origin);
  const ProjectedScan w = transform_scan(p, {1.0, 2.0, kPi / 2});
  EXPECT_NEAR(w.rays[0].origin.x, 1.0, 1e-12);
  EXPECT_NEAR(w.rays[0].end.x, 1.0, 1e-9);
  EXPECT_NEAR(w.rays[0].end.y, 3.0, 1e-9);
}

TEST(ScanTiming, SpreadOverPeriodReplacesLoggedTimes) {
  LidarScan scan = scan_of({1, 1, 1, 1, 1}, {0, 0, 0, 0, 0});
  RayTimingOptions timing;
  timing.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  timing.utime_marks_scan_end = true;
  assign_ray_times(scan, timing, 200);
  EXPECT_EQ(scan.ray_times_us, (std::vector<TimestampUs>{800, 850, 900, 950, 1000}));
  timing.utime_marks_scan_end = false;
  timing.first_ray_first = false;
  assign_ray_times(scan, timing, 200);
  EXPECT_EQ(scan.ray_times_us, (std::vector<TimestampUs>{1200, 1150, 1100, 1050, 1000}));
  timing = {};
  timing.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  timing.time_offset_us = -50;  // measured 50 us before the spread times
  assign_ray_times(scan, timing, 200);
  EXPECT_EQ(scan.ray_times_us, (std::vector<TimestampUs>{750, 800, 850, 900, 950}));
}

// kAuto, the default: per-ray times that span a plausible part of the scan period (the
// simulator's: ray k at k/3000 s, 99.7 ms of a 100 ms period) are kept; times 1 us apart (the
// 2017 logs: 208 rays in 208 us of a 200 ms revolution) are spread over the period.
TEST(ScanTiming, AutoKeepsPlausibleLoggedTimesAndSpreadsCollapsedOnes) {
  RayTimingOptions timing;
  ASSERT_EQ(timing.mode, RayTimingOptions::Mode::kAuto);
  LidarScan sim = scan_of(std::vector<float>(300, 1.0f), std::vector<float>(300, 0.0f));
  sim.utime = 5'000'000;
  for (int k = 0; k < 300; ++k)
    sim.ray_times_us[static_cast<std::size_t>(k)] = sim.utime + (k * 1'000'000 + 1500) / 3000;
  const std::vector<TimestampUs> simulated = sim.ray_times_us;
  EXPECT_TRUE(logged_ray_times_plausible(sim, 100'000));
  EXPECT_FALSE(assign_ray_times(sim, timing, 100'000));
  EXPECT_EQ(sim.ray_times_us, simulated);

  LidarScan real = scan_of(std::vector<float>(208, 1.0f), std::vector<float>(208, 0.0f));
  for (int k = 0; k < 208; ++k) real.ray_times_us[static_cast<std::size_t>(k)] = real.utime + 10 + k;
  EXPECT_FALSE(logged_ray_times_plausible(real, 200'000));
  EXPECT_TRUE(assign_ray_times(real, timing, 200'000));
  EXPECT_EQ(real.ray_times_us.front(), real.utime - 200'000);  // utime marks the scan's end
  EXPECT_EQ(real.ray_times_us.back(), real.utime);

  // Logged times spanning far more than a revolution are not one scan's: spread.
  LidarScan stretched = sim;
  for (TimestampUs& t : stretched.ray_times_us) t = sim.utime + 2 * (t - sim.utime);
  EXPECT_FALSE(logged_ray_times_plausible(stretched, 50'000));
  // No period (the first scan): nothing to decide with, the times stay.
  LidarScan first = real;
  first.ray_times_us.assign(208, first.utime);
  EXPECT_FALSE(assign_ray_times(first, timing, 0));
  EXPECT_EQ(first.ray_times_us, std::vector<TimestampUs>(208, first.utime));
}

TEST(ScanCheck, RejectsInconsistentArrays) {
  LidarScan scan = scan_of({1, 1}, {0, 0});
  EXPECT_FALSE(scan_problem(scan));
  scan.angles_rad.pop_back();
  EXPECT_TRUE(scan_problem(scan));
  EXPECT_TRUE(scan_problem(LidarScan{}));
}

}  // namespace
}  // namespace botlab::slam
