// When SLAM publishes its map (botlab/slam/map_schedule.hpp): the period for maps of the BotLab
// arena's size, a byte budget for building-sized maps, and the final map of an offline run
// (SlamNode::finish) always published.
#include "botlab/slam/map_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/slam_node.hpp"
#include "botlab/slam/slam_core.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab {
namespace {

constexpr double kHalfRoomM = 2.0;  // a square room, walls at x, y = +-2 m
constexpr int kRays = 90;
constexpr TimestampUs kScanPeriodUs = 200000;  // 5 Hz

// The robot drives a slow circle in the room.
Pose2 robot_at(TimestampUs t) {
  const double s = us_to_seconds(t);
  return {0.5 * std::cos(0.1 * s), 0.5 * std::sin(0.1 * s), 0.1 * s + kPi / 2};
}

// Range from `p` along world angle `a` to the room's walls.
double cast(const Pose2& p, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = 1e9;
  if (std::abs(dx) > 1e-9) best = std::min(best, ((dx > 0 ? kHalfRoomM : -kHalfRoomM) - p.x) / dx);
  if (std::abs(dy) > 1e-9) best = std::min(best, ((dy > 0 ? kHalfRoomM : -kHalfRoomM) - p.y) / dy);
  return best;
}

// A clockwise scan at `utime`, every ray at that instant.
slam::LidarScan scan_at(TimestampUs utime) {
  slam::LidarScan scan;
  scan.utime = utime;
  const Pose2 p = robot_at(utime);
  for (int i = 0; i < kRays; ++i) {
    const double sensor_angle = 2 * kPi * (kRays - 1 - i) / kRays;
    scan.angles_rad.push_back(static_cast<float>(sensor_angle));
    scan.ranges_m.push_back(static_cast<float>(cast(p, p.theta - sensor_angle)));
    scan.ray_times_us.push_back(utime);
  }
  return scan;
}

struct PublishedMap {
  TimestampUs utime;
  std::size_t cells;
};

// Mapping only from the true poses: `seconds` of 5 Hz scans on a map of `width` x `width` cells;
// the maps the core says are due.
std::vector<PublishedMap> due_maps(int width, double seconds, const slam::SlamOptions& base = {}) {
  slam::SlamOptions o = base;
  o.mode = slam::SlamMode::kMappingOnly;
  o.map.width_cells = o.map.height_cells = width;
  o.map.origin = {-0.5 * width * o.map.meters_per_cell, -0.5 * width * o.map.meters_per_cell};
  slam::SlamCore core(o);
  std::vector<PublishedMap> maps;
  auto collect = [&](const std::vector<slam::ScanOutcome>& outcomes) {
    for (const slam::ScanOutcome& out : outcomes) {
      if (out.map_due) maps.push_back({out.utime, core.map().num_cells()});
    }
  };
  const TimestampUs end = seconds_to_us(seconds);
  for (TimestampUs t = 0; t <= end; t += kScanPeriodUs / 4) {
    collect(core.add_reference_pose({t, robot_at(t)}));
    if (t % kScanPeriodUs == 0) collect(core.add_scan(scan_at(t)));
  }
  collect(core.finish());
  EXPECT_GE(core.counters().scans_processed, static_cast<uint64_t>(seconds * 5));
  EXPECT_EQ(core.counters().map_growths, 0u);
  return maps;
}

TEST(MapInterval, ArenaMapsKeepThePeriodBuildingMapsAreSpacedByTheBudget) {
  const slam::SlamOptions defaults;
  EXPECT_EQ(defaults.map_period_s, 1.0);
  EXPECT_EQ(slam::map_interval_s(defaults.map_period_s, defaults.map_bytes_per_s, 200 * 200), 1.0);
  EXPECT_EQ(slam::map_interval_s(defaults.map_period_s, defaults.map_bytes_per_s, 500 * 500), 1.0);
  EXPECT_GE(slam::map_interval_s(defaults.map_period_s, defaults.map_bytes_per_s, 1600 * 1600), 10.0);
  EXPECT_DOUBLE_EQ(slam::map_interval_s(0.5, 100000.0, 1000000), 10.0);
  EXPECT_EQ(slam::map_interval_s(0.5, 0.0, 100000000), 0.5);       // no budget
  EXPECT_EQ(slam::map_interval_s(20.0, 100000.0, 1000000), 20.0);  // the period is longer

  slam::SlamOptions bad;
  bad.map_bytes_per_s = -1.0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  bad.map_bytes_per_s = std::nan("");
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

TEST(MapSchedule, AnArenaSizedMapIsDueEveryPeriodAsBefore) {
  const std::vector<PublishedMap> maps = due_maps(200, 20.2);
  ASSERT_EQ(maps.size(), 21u);  // from the first processed scan on, every second
  for (std::size_t i = 0; i < maps.size(); ++i) {
    EXPECT_EQ(maps[i].utime, maps.front().utime + seconds_to_us(static_cast<double>(i)));
  }
}

TEST(MapSchedule, ABuildingSizedMapStaysUnderTheByteBudget) {
  const slam::SlamOptions defaults;
  const double seconds = 60.2;
  const std::vector<PublishedMap> maps = due_maps(1600, seconds);
  ASSERT_GE(maps.size(), 2u);
  uint64_t bytes = 0;
  for (const PublishedMap& m : maps) bytes += m.cells;
  // Every map after the first has waited its own size over the budget.
  EXPECT_LE(static_cast<double>(bytes - maps.front().cells), defaults.map_bytes_per_s * seconds);
  for (std::size_t i = 1; i < maps.size(); ++i) {
    const double gap_s = us_to_seconds(maps[i].utime - maps[i - 1].utime);
    EXPECT_GE(gap_s, static_cast<double>(maps[i].cells) / defaults.map_bytes_per_s);
    EXPECT_LT(gap_s,
              static_cast<double>(maps[i].cells) / defaults.map_bytes_per_s + us_to_seconds(kScanPeriodUs) + 1e-6);
  }
  // Without the budget the same run publishes every second: 25 times the bytes.
  slam::SlamOptions unlimited;
  unlimited.map_bytes_per_s = 0.0;
  EXPECT_EQ(due_maps(1600, seconds, unlimited).size(), 61u);
}

// The SLAM node on messages: mapping only from a reference channel.
struct NodeRun {
  std::vector<NodeMessage> messages;  // everything published, handle() then finish()
  TimestampUs last_pose_utime = 0;
};

NodeRun run_node(double seconds) {
  SlamNodeOptions node_options;
  node_options.channels.reference = "REFERENCE";
  slam::SlamOptions o;
  o.mode = slam::SlamMode::kMappingOnly;
  SlamNode node(node_options, o);
  NodeRun run;
  auto keep = [&](const std::vector<NodeMessage>& out) {
    run.messages.insert(run.messages.end(), out.begin(), out.end());
  };
  const TimestampUs end = seconds_to_us(seconds);
  for (TimestampUs t = 0; t <= end; t += kScanPeriodUs / 4) {
    lcmtypes::pose_xyt_t pose;
    const Pose2 p = robot_at(t);
    pose.utime = t;
    pose.x = static_cast<float>(p.x);
    pose.y = static_cast<float>(p.y);
    pose.theta = static_cast<float>(p.theta);
    keep(node.handle("REFERENCE", encode_message(pose), t));
    if (t % kScanPeriodUs != 0) continue;
    const slam::LidarScan scan = scan_at(t);
    lcmtypes::lidar_t lidar;
    lidar.utime = t;
    lidar.num_ranges = kRays;
    lidar.ranges = scan.ranges_m;
    lidar.thetas = scan.angles_rad;
    lidar.times = scan.ray_times_us;
    lidar.intensities.assign(kRays, 0.0f);
    keep(node.handle(channels::kLidar, encode_message(lidar), t));
  }
  keep(node.finish());
  for (const NodeMessage& m : run.messages) {
    if (m.channel == channels::kSlamPose) run.last_pose_utime = decode_message<lcmtypes::pose_xyt_t>(m.data)->utime;
  }
  return run;
}

std::vector<TimestampUs> map_utimes(const NodeRun& run) {
  std::vector<TimestampUs> utimes;
  for (const NodeMessage& m : run.messages) {
    if (m.channel == channels::kSlamMap) utimes.push_back(decode_message<lcmtypes::occupancy_grid_t>(m.data)->utime);
  }
  return utimes;
}

TEST(MapSchedule, AnOfflineRunEndsWithItsLastMapEvenBeforeThePeriodElapsed) {
  // Scans to 2.8 s, the first processed at once (0 s: ray timing auto no longer holds the first
  // scans back): maps due at 0, 1 and 2 s; the last scan's map (2.8 s) comes at the end.
  const NodeRun run = run_node(2.8);
  ASSERT_EQ(run.last_pose_utime, seconds_to_us(2.8));
  const std::vector<TimestampUs> maps = map_utimes(run);
  ASSERT_EQ(maps.size(), 4u);
  EXPECT_EQ(maps[0], 0);
  EXPECT_EQ(maps[1] - maps[0], seconds_to_us(1.0));
  EXPECT_EQ(maps[2] - maps[1], seconds_to_us(1.0));
  EXPECT_EQ(maps[3], seconds_to_us(2.8));
  EXPECT_EQ(run.messages.back().channel, channels::kSlamMap);

  // When the last scan's map was due anyway, it is not published twice.
  const NodeRun due = run_node(3.0);
  ASSERT_EQ(due.last_pose_utime, seconds_to_us(3.0));
  const std::vector<TimestampUs> due_maps = map_utimes(due);
  ASSERT_EQ(due_maps.size(), 4u);
  EXPECT_EQ(due_maps[3] - due_maps[2], seconds_to_us(1.0));
  EXPECT_EQ(due_maps[3], seconds_to_us(3.0));
}

}  // namespace
}  // namespace botlab
