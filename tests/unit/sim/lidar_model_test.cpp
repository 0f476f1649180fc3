#include "sim/lib/lidar_model.hpp"

#include <gtest/gtest.h>

#include "sim/lib/world_builder.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

LidarOptions exact_lidar() {
  LidarOptions o;
  o.range_noise_std_m = 0.0;
  o.dropout_probability = 0.0;
  return o;
}

// One full scan with the robot moving from pose0 to pose1 over the scan's period.
LidarScan one_scan(LidarModel& lidar, const Pose2& pose0, const Pose2& pose1, TimestampUs period) {
  std::vector<LidarScan> scans;
  lidar.sweep(0, pose0, period, pose1, scans);
  EXPECT_EQ(scans.size(), 1u);
  return scans.empty() ? LidarScan{} : scans.front();
}

TEST(LidarModel, RangesInASquareRoomMatchTheAnalyticDistance) {
  const double half = 2.0;
  const World room = testing::square_room(half);
  LidarModel lidar(exact_lidar(), room, 1);
  const Pose2 pose{0.0, 0.0, 0.3};
  const LidarScan scan = one_scan(lidar, pose, pose, 100000);
  ASSERT_EQ(scan.rays.size(), 300u);
  for (const LidarRay& ray : scan.rays) {
    const double phi = pose.theta - ray.theta_rad;  // clockwise sensor angle
    EXPECT_NEAR(ray.range_m, testing::square_room_range(half, phi), 1e-9) << "theta " << ray.theta_rad;
    EXPECT_EQ(ray.intensity, 47.0);
  }
}

TEST(LidarModel, AnglesDescendClockwiseAndTimesSpreadOverTheTurn) {
  const World room = testing::square_room(2.0);
  LidarModel lidar(exact_lidar(), room, 1);
  const LidarScan scan = one_scan(lidar, {}, {}, 100000);
  ASSERT_EQ(scan.rays.size(), 300u);
  EXPECT_EQ(scan.utime, 0);
  EXPECT_EQ(scan.rays.front().utime, 0);
  EXPECT_GT(scan.rays.back().utime, 99000);
  EXPECT_LT(scan.rays.back().utime, 100000);
  EXPECT_EQ(scan.end_utime, scan.rays.back().utime);
  for (std::size_t i = 1; i < scan.rays.size(); ++i) {
    EXPECT_LT(scan.rays[i].theta_rad, scan.rays[i - 1].theta_rad);
    EXPECT_GT(scan.rays[i].utime, scan.rays[i - 1].utime);
  }
  EXPECT_LT(scan.rays.front().theta_rad, 2.0 * kPi);
  EXPECT_GT(scan.rays.back().theta_rad, 0.0);
}

TEST(LidarModel, ClockwiseHeadAnglesAscendAndRaysAreHandedOutAsTaken) {
  const World room = testing::square_room(2.0);
  LidarOptions o = exact_lidar();
  o.head_turns_clockwise = true;
  LidarModel lidar(o, room, 1);
  std::vector<LidarScan> scans;
  std::vector<std::pair<int, LidarRay>> taken;
  lidar.sweep(0, {}, 50000, {}, scans, &taken);
  EXPECT_TRUE(scans.empty());
  ASSERT_EQ(taken.size(), 150u);  // half a turn, handed out before the scan completes
  lidar.sweep(50000, {}, 100000, {}, scans, &taken);
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(taken.size(), 300u);
  for (std::size_t i = 0; i < 300; ++i) {
    EXPECT_EQ(taken[i].first, static_cast<int>(i));
    EXPECT_EQ(taken[i].second.utime, scans[0].rays[i].utime);
    EXPECT_DOUBLE_EQ(taken[i].second.theta_rad, 2.0 * kPi * (i + 0.5) / 300);
    EXPECT_DOUBLE_EQ(taken[i].second.range_m, scans[0].rays[i].range_m);
  }
  EXPECT_EQ(lidar.next_ray_time_us(), 100000);
}

TEST(LidarModel, ClockwiseAngleOfAWallOnTheRight) {
  // A box 1 m to the robot's right (world -y, robot heading +x) is seen at sensor angle +pi/2.
  GridBuilder b(4.0, 4.0, 0.05, {-2.0, -2.0}, kFreeOdds);
  b.fill_rect({-0.2, -1.2}, {0.2, -1.0}, kWallOdds);
  const World w(b.grid());
  LidarModel lidar(exact_lidar(), w, 1);
  const LidarScan scan = one_scan(lidar, {}, {}, 100000);
  for (const LidarRay& ray : scan.rays) {
    const bool right = std::abs(ray.theta_rad - kPi / 2) < 0.05;
    if (right) {
      EXPECT_NEAR(ray.range_m, 1.0 / std::cos(ray.theta_rad - kPi / 2), 1e-9);
    } else if (std::abs(ray.theta_rad - 3 * kPi / 2) < 0.5) {
      EXPECT_EQ(ray.range_m, 0.0) << "nothing on the left";
    }
  }
}

TEST(LidarModel, EachRayIsTakenFromThePoseAtItsTime) {
  // The robot turns 0.6 rad during the scan; every ray must match the room seen from the heading
  // it had at that ray's time, not the scan's start or end heading.
  const double half = 2.0;
  const World room = testing::square_room(half);
  LidarModel lidar(exact_lidar(), room, 1);
  const LidarScan scan = one_scan(lidar, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.6}, 100000);
  for (const LidarRay& ray : scan.rays) {
    const double heading = 0.6 * static_cast<double>(ray.utime) / 100000.0;
    EXPECT_NEAR(ray.range_m, testing::square_room_range(half, heading - ray.theta_rad), 1e-9);
  }
}

TEST(LidarModel, NoReturnsAreRangeZero) {
  const World room = testing::square_room(2.0);
  LidarOptions far = exact_lidar();
  far.max_range_m = 1.5;  // every wall is at least 2 m away
  LidarModel short_lidar(far, room, 1);
  for (const LidarRay& r : one_scan(short_lidar, {}, {}, 100000).rays) {
    EXPECT_EQ(r.range_m, 0.0);
    EXPECT_EQ(r.intensity, 0.0);
  }
  LidarOptions dropping = exact_lidar();
  dropping.dropout_probability = 1.0;
  LidarModel dropout_lidar(dropping, room, 1);
  for (const LidarRay& r : one_scan(dropout_lidar, {}, {}, 100000).rays) EXPECT_EQ(r.range_m, 0.0);
}

TEST(LidarModel, NoiseHasTheConfiguredSpread) {
  const double half = 2.0;
  const World room = testing::square_room(half);
  LidarOptions noisy = exact_lidar();
  noisy.range_noise_std_m = 0.02;
  LidarModel lidar(noisy, room, 7);
  std::vector<LidarScan> scans;
  lidar.sweep(0, {}, 2000000, {}, scans);  // 20 scans
  ASSERT_EQ(scans.size(), 20u);
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  for (const LidarScan& s : scans) {
    for (const LidarRay& r : s.rays) {
      const double e = r.range_m - testing::square_room_range(half, -r.theta_rad);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.02, 0.002);
}

TEST(LidarModel, ScansFollowEachOtherWithoutGapsAcrossSweeps) {
  const World room = testing::square_room(2.0);
  LidarModel lidar(exact_lidar(), room, 1);
  std::vector<LidarScan> scans;
  for (TimestampUs t = 0; t < 1000000; t += 1000) lidar.sweep(t, {}, t + 1000, {}, scans);
  ASSERT_EQ(scans.size(), 10u);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(scans[k].utime, static_cast<TimestampUs>(k) * 100000);
    EXPECT_EQ(scans[k].rays.size(), 300u);
  }
}

TEST(LidarModel, RejectsBadOptions) {
  const World room = testing::square_room(2.0);
  LidarOptions o;
  o.rays_per_scan = 0;
  EXPECT_THROW(LidarModel(o, room, 1), std::invalid_argument);
  o = LidarOptions{};
  o.max_range_m = o.min_range_m;
  EXPECT_THROW(LidarModel(o, room, 1), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::sim
