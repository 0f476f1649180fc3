#include "botlab/slam/slam_core.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>

#include "botlab/evaluation/trajectory_comparison.hpp"
#include "tests/support/segment_world.hpp"

namespace botlab::slam {
namespace {

using evaluation::compare_trajectories;
using evaluation::TrajectoryErrors;

// A rectangular room (x in [-1.925, 1.925], y in [-1.425, 1.425], walls through cell centres of
// a 5 cm grid at -5, -5) with a pillar, and a clockwise lidar that sees it.
using test::Segment;
const std::vector<Segment> kWalls{{{-1.925, -1.425}, {1.925, -1.425}}, {{1.925, -1.425}, {1.925, 1.425}},
                                  {{1.925, 1.425}, {-1.925, 1.425}},   {{-1.925, 1.425}, {-1.925, -1.425}},
                                  {{0.775, 0.275}, {1.175, 0.275}},    {{1.175, 0.275}, {1.175, 0.675}},
                                  {{1.175, 0.675}, {0.775, 0.675}},    {{0.775, 0.675}, {0.775, 0.275}}};

double cast(Point2 o, double angle) { return test::cast_ray(kWalls, o, angle); }

// A scan of `rays` rays over one revolution from `start_us` to `start_us + period_us`, the robot
// moving along `truth`; stamped at its end, rays logged 1 us apart as in the 2017 logs.
LidarScan make_scan(const std::function<Pose2(TimestampUs)>& truth, TimestampUs start_us, TimestampUs period_us,
                    int rays) {
  LidarScan scan;
  scan.utime = start_us + period_us;
  for (int i = 0; i < rays; ++i) {
    const TimestampUs t = start_us + period_us * i / (rays - 1);
    const Pose2 p = truth(t);
    const double sensor_angle = 2 * kPi * (rays - 1 - i) / rays;  // descending, clockwise
    scan.ranges_m.push_back(static_cast<float>(cast({p.x, p.y}, p.theta - sensor_angle)));
    scan.angles_rad.push_back(static_cast<float>(sensor_angle));
    scan.ray_times_us.push_back(scan.utime + i);
  }
  return scan;
}

struct CoreRun {
  std::vector<StampedPose2> estimates;
  std::vector<StampedPose2> truth;
  OccupancyGrid map;
};

// Feeds `seconds` of odometry (100 Hz, `odometry_of(truth)`) and scans (5 Hz) to a core.
CoreRun run_core(SlamCore& core, const std::function<Pose2(TimestampUs)>& truth,
                 const std::function<Pose2(TimestampUs)>& odometry, double seconds, bool reference_is_truth) {
  CoreRun run;

  const TimestampUs period = 200000;
  const TimestampUs end = seconds_to_us(seconds);
  TimestampUs next_scan = 0;
  for (TimestampUs t = 0; t <= end; t += 10000) {
    std::vector<ScanOutcome> out =
        reference_is_truth ? core.add_reference_pose({t, truth(t)}) : core.add_odometry({t, odometry(t)});
    if (t >= next_scan + period) {
      auto more = core.add_scan(make_scan(truth, next_scan, period, 180));
      out.insert(out.end(), more.begin(), more.end());
      next_scan += period;
    }
    for (const ScanOutcome& o : out) {
      run.estimates.push_back({o.utime, o.pose});
      run.truth.push_back({o.utime, truth(o.utime)});
    }
  }
  for (const ScanOutcome& o : core.finish()) {
    run.estimates.push_back({o.utime, o.pose});
    run.truth.push_back({o.utime, truth(o.utime)});
  }
  run.map = core.map();
  return run;
}

// Fraction of occupied cells within one cell of a wall.
double occupied_on_walls(const OccupancyGrid& map) {
  std::size_t occupied = 0, on_wall = 0;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (map.log_odds({x, y}) <= 0) continue;
      ++occupied;
      const Point2 c = map.cell_center({x, y});
      double best = 1e9;
      for (const Segment& s : kWalls) {
        const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
        const double u = std::clamp(((c.x - s.a.x) * ex + (c.y - s.a.y) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
        best = std::min(best, std::hypot(c.x - s.a.x - u * ex, c.y - s.a.y - u * ey));
      }
      on_wall += best <= 1.01 * map.meters_per_cell();
    }
  }
  return occupied ? static_cast<double>(on_wall) / static_cast<double>(occupied) : 0.0;
}

Pose2 spinning(TimestampUs t) { return {0.2, -0.1, 3.0 * us_to_seconds(t)}; }

TEST(SlamCore, MovingScanWhileRotatingPutsWallsWhereTheyAre) {
  SlamOptions o;
  o.mode = SlamMode::kMappingOnly;
  o.ray_timing.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  SlamCore core(o);
  const CoreRun run = run_core(core, spinning, spinning, 3.0, true);
  EXPECT_GT(core.counters().scans_processed, 10u);
  EXPECT_GT(occupied_on_walls(run.map), 0.97);

  // The logged 1 us ray times hide the rotation: the walls smear.
  SlamOptions logged = o;
  logged.ray_timing.mode = RayTimingOptions::Mode::kLogged;
  SlamCore smeared(logged);
  EXPECT_LT(occupied_on_walls(run_core(smeared, spinning, spinning, 3.0, true).map), 0.7);
}

TEST(SlamCore, WrongAngleConventionMirrorsTheMap) {
  SlamOptions o;
  o.mode = SlamMode::kMappingOnly;
  o.ray_timing.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  SlamCore core(o);
  const Pose2 still{0.3, 0.2, 0.4};
  auto truth = [&](TimestampUs) { return still; };

  {
    const TimestampUs period = 200000;
    for (TimestampUs t = 0; t <= 1000000; t += 10000) core.add_reference_pose({t, still});
    LidarScan scan = make_scan(truth, 0, period, 360);
    scan.convention = AngleConvention::kCounterClockwise;  // wrong for this sensor
    core.add_scan(scan);
    core.finish();
  }
  EXPECT_LT(occupied_on_walls(core.map()), 0.5);
}

// Drives an ellipse around the pillar; odometry over-reads translation by 4 % and rotation by 3 %.
Pose2 ellipse(TimestampUs t) {
  const double s = us_to_seconds(t) * 0.5;
  return {-0.4 + 1.0 * std::cos(s) - 1.0, 0.7 * std::sin(s),
          wrap_angle(std::atan2(0.7 * std::cos(s), -1.0 * std::sin(s)))};
}
Pose2 biased_odometry(TimestampUs t) {
  // Integrate the truth's increments with scale errors.
  static std::vector<Pose2> cache;
  const std::size_t k = static_cast<std::size_t>(t / 10000);
  if (cache.empty()) cache.push_back(ellipse(0));
  while (cache.size() <= k) {
    const TimestampUs tk = static_cast<TimestampUs>(cache.size()) * 10000;
    const Pose2 step = ellipse(tk - 10000).between(ellipse(tk));
    cache.push_back(cache.back().compose({1.04 * step.x, 1.04 * step.y, 1.03 * step.theta}));
  }
  return cache[k];
}

TEST(SlamCore, FullSlamCorrectsBiasedOdometry) {
  SlamOptions o;
  o.initial_pose = ellipse(200000);  // the pose at the first scan
  o.filter.num_particles = 300;
  o.action.rot_var_per_rot2 = 0.02;
  o.action.trans_var_per_trans2 = 0.02;
  o.ray_timing.mode = RayTimingOptions::Mode::kSpreadOverPeriod;
  SlamCore core(o);
  const CoreRun run = run_core(core, ellipse, biased_odometry, 12.0, false);
  const TrajectoryErrors slam = compare_trajectories(run.estimates, run.truth);
  // Odometry error at the same times, in the same frame (first poses equal).
  std::vector<StampedPose2> odo;
  for (const auto& e : run.estimates) odo.push_back({e.utime, biased_odometry(e.utime)});
  const TrajectoryErrors raw = compare_trajectories(odo, run.truth);
  EXPECT_GT(raw.final_distance_m, 0.15);
  EXPECT_LT(slam.rms_distance_m, 0.04);
  EXPECT_LT(slam.final_distance_m, 0.05);
  EXPECT_GT(occupied_on_walls(run.map), 0.9);
}

TEST(SlamCore, SameSeedSameEstimates) {
  auto poses = [](uint64_t seed) {
    SlamOptions o;
    o.seed = seed;
    o.initial_pose = ellipse(200000);  // the pose at the first scan
    o.filter.num_particles = 100;
    SlamCore core(o);
    std::vector<double> xs;
    for (const auto& e : run_core(core, ellipse, biased_odometry, 4.0, false).estimates) xs.push_back(e.pose.x);
    return xs;
  };
  EXPECT_EQ(poses(3), poses(3));
  EXPECT_NE(poses(3), poses(4));
}

TEST(SlamCore, ActionOnlyFollowsOdometryWithoutAMap) {
  SlamOptions o;
  o.mode = SlamMode::kActionOnly;
  o.initial_pose = ellipse(200000);  // the pose at the first scan
  o.filter.num_particles = 200;
  SlamCore core(o);
  const CoreRun run = run_core(core, ellipse, biased_odometry, 4.0, false);
  EXPECT_FALSE(core.has_map());
  ASSERT_FALSE(run.estimates.empty());
  const StampedPose2& last = run.estimates.back();
  EXPECT_LT(distance(last.pose, biased_odometry(last.utime)), 0.1);
}

TEST(SlamCore, LocalizationOnlyNeedsAMapAndTracksOnIt) {
  SlamOptions o;
  o.mode = SlamMode::kLocalizationOnly;
  EXPECT_THROW(SlamCore{o}, std::invalid_argument);
  // The map: built by mapping only from the truth.
  SlamOptions m;
  m.mode = SlamMode::kMappingOnly;
  SlamCore mapper(m);
  const OccupancyGrid map = run_core(mapper, ellipse, ellipse, 13.0, true).map;
  o.initial_pose = ellipse(200000);  // the pose at the first scan
  o.filter.num_particles = 300;
  o.action.rot_var_per_rot2 = 0.02;
  o.action.trans_var_per_trans2 = 0.02;
  SlamCore core(o, map);
  const CoreRun run = run_core(core, ellipse, biased_odometry, 12.0, false);
  EXPECT_LT(compare_trajectories(run.estimates, run.truth).rms_distance_m, 0.04);
}

TEST(SlamCore, CountsInconsistentAndUnpairedScans) {
  SlamCore core(SlamOptions{});
  LidarScan bad = make_scan(ellipse, 0, 200000, 10);
  bad.angles_rad.pop_back();
  core.add_scan(bad);
  core.add_scan(make_scan(ellipse, 200000, 200000, 10));  // no odometry at all
  core.finish();
  EXPECT_EQ(core.counters().scans_inconsistent, 1u);
  EXPECT_EQ(core.counters().scans_unpaired, 1u);
  EXPECT_EQ(core.counters().scans_processed, 0u);
}

// Ray timing auto decides each scan as it arrives: the first scans (arrival rate not yet known)
// keep their logged times and are processed by the add_scan call that delivers them, both for a
// 5 Hz rotating lidar (spread once the steady rate is known) and for scans seconds apart (a
// log's selection of scans: logged throughout). Before, the first kMinGaps scans waited for the
// rate: their poses came out up to four gaps late.
TEST(SlamCore, AutoRayTimingProcessesTheFirstScansAtOnce) {
  for (const TimestampUs gap : {TimestampUs{200'000}, TimestampUs{3'300'000}}) {
    SlamOptions o;
    o.initial_pose = ellipse(gap);
    ASSERT_EQ(o.ray_timing.mode, RayTimingOptions::Mode::kAuto);
    SlamCore core(o);
    const int scans = 12;
    TimestampUs t = 0;
    for (int k = 0; k < scans; ++k) {
      const TimestampUs start = k * gap;
      for (; t <= start + gap + 10000; t += 10000) core.add_odometry({t, ellipse(t)});  // past its last ray
      const std::vector<ScanOutcome> out = core.add_scan(make_scan(ellipse, start, gap, 180));
      ASSERT_EQ(out.size(), 1u) << "gap " << gap << " us, scan " << k << ": not processed when it arrived";
      EXPECT_EQ(out.front().utime, start + gap);
    }
    EXPECT_TRUE(core.finish().empty());
    const uint64_t* chosen = core.counters().ray_timing;
    const auto count = [&](RayTimingChoice c) { return chosen[static_cast<std::size_t>(c)]; };
    EXPECT_EQ(count(RayTimingChoice::kLoggedRateUnknown), ScanPeriodEstimator::kMinGaps);
    if (gap == 200'000) {
      EXPECT_EQ(count(RayTimingChoice::kSpread), scans - ScanPeriodEstimator::kMinGaps);
    } else {
      EXPECT_EQ(count(RayTimingChoice::kLoggedIrregular), scans - ScanPeriodEstimator::kMinGaps);
    }
  }
}

// The auto max range reads the first `scans` scans as they arrive: each scan uses the value from
// the scans received so far, and the choice is fixed after them.
TEST(SlamCore, AutoMaxRangeReadsTheFirstScansWithoutWaiting) {
  SlamOptions o;
  o.auto_max_range.min_m = 0.5;
  ASSERT_EQ(o.auto_max_range.scans, 5);
  SlamCore core(o);
  for (int k = 0; k < 7; ++k) {
    LidarScan scan;
    scan.utime = (k + 1) * 3'000'000;
    scan.ranges_m.assign(100, static_cast<float>(k + 1));  // scan k reads k + 1 m everywhere
    for (int i = 0; i < 100; ++i) scan.angles_rad.push_back(static_cast<float>(2.0 * kPi * (99 - i) / 100.0));
    scan.ray_times_us.assign(100, scan.utime);
    core.add_scan(scan);
    EXPECT_TRUE(core.max_range_from_data());
    // 1.5 x the 99th percentile of the ranges read: scan k's own while k < 5, then scan 4's (5 m).
    EXPECT_NEAR(core.max_range_m(), 1.5 * std::min(k + 1, 5), 0.08) << "after scan " << k;
  }
  SlamOptions bad;
  bad.auto_max_range.scans = 0;
  EXPECT_THROW(SlamCore{bad}, std::invalid_argument);
}

TEST(SlamCore, LocalSubmapTrackingNeedsACountOfNodes) {
  for (const int nodes : {-1, 1001}) {
    SlamOptions o;
    o.matching.track_in_local_submap_nodes = nodes;
    EXPECT_THROW(SlamCore{o}, std::invalid_argument) << nodes;
  }
  SlamOptions o;
  o.matching.track_in_local_submap_nodes = 1;
  EXPECT_NO_THROW(SlamCore{o});
}

TEST(SlamCore, AugmentedMclOutsideLocalizationIsRefused) {
  SlamOptions o;
  o.filter.augmented.enabled = true;
  EXPECT_THROW(SlamCore{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam
