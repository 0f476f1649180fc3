// The `motion_controller` program's default mode on an in-process LCM (memq://): PathFollowerNode
// behind the node layer's LcmNodeAdapter follows a map-frame path with ODOMETRY moved into the map frame by
// SLAM_POSE (BotLab's method). An ideal unicycle on simulated time; its odometry lives in a frame
// that differs from the map's by a known rigid transform, and SLAM_POSE reports the true map pose
// at 10 Hz, 0.1 s late (a scan is processed after it ends).
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <optional>

#include <lcm/lcm-cpp.hpp>

#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/path_follower_node.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {
namespace {

struct LastCommand {
  std::optional<lcmtypes::mbot_motor_command_t> command;
  void on_command(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_motor_command_t* m) {
    command = *m;
  }
};

void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {}
}

struct DriveResult {
  Pose2 map_pose;       // where the robot ended, in the map frame
  Pose2 odometry_pose;  // and what its odometry says
  uint64_t map_poses_used = 0;
};

// Drives the unicycle from map pose `start` along `goals` (map frame) for at most 60 s.
DriveResult drive(const Pose2& start, const Pose2& odom_in_map, const std::vector<Pose2>& goals, bool publish_slam) {
  lcm::LCM lcm("memq://");
  EXPECT_TRUE(lcm.good());
  PathFollowerNode follower(standalone_path_follower_options(RtrOptions{}));
  LcmNodeAdapter node(lcm, follower);
  LastCommand last;
  lcm.subscribe(channels::kMotorCommand, &LastCommand::on_command, &last);

  lcmtypes::robot_path_t path{};
  path.utime = 1;
  for (const Pose2& g : goals)
    path.path.push_back({1, static_cast<float>(g.x), static_cast<float>(g.y), static_cast<float>(g.theta)});
  path.path_length = static_cast<int32_t>(path.path.size());

  const Pose2 map_to_odom = odom_in_map.inverse();
  Pose2 truth = start;                          // map frame
  std::deque<lcmtypes::pose_xyt_t> slam_queue;  // published 0.1 s after their utime
  const int64_t dt_us = 10000;
  bool path_sent = false;
  for (int64_t t = 1'000'000; t < 61'000'000; t += dt_us) {
    const Pose2 odom = map_to_odom.compose(truth);
    lcmtypes::odometry_t o{};
    o.utime = t;
    o.x = static_cast<float>(odom.x);
    o.y = static_cast<float>(odom.y);
    o.theta = static_cast<float>(odom.theta);
    if (publish_slam && (t / dt_us) % 10 == 0) {
      lcmtypes::pose_xyt_t s{};
      s.utime = t;
      s.x = static_cast<float>(truth.x);
      s.y = static_cast<float>(truth.y);
      s.theta = static_cast<float>(truth.theta);
      slam_queue.push_back(s);
    }
    while (!slam_queue.empty() && slam_queue.front().utime + 100000 <= t) {
      lcm.publish(channels::kSlamPose, &slam_queue.front());
      slam_queue.pop_front();
    }
    lcm.publish(channels::kOdometry, &o);
    if (!path_sent && t >= 1'500'000) {
      lcm.publish(channels::kControllerPath, &path);
      path_sent = true;
    }
    drain(lcm);
    if (!last.command) continue;
    const double dt = dt_us * 1e-6;
    const double v = last.command->trans_v, w = last.command->angular_v;
    const double th = truth.theta + w * dt / 2;
    truth = {truth.x + v * dt * std::cos(th), truth.y + v * dt * std::sin(th), wrap_angle(truth.theta + w * dt)};
    if (path_sent && follower.controller().phase() == RtrPhase::kDone) break;
  }
  EXPECT_EQ(follower.controller().phase(), RtrPhase::kDone);
  EXPECT_EQ(follower.counters().paths, 1u);
  return {truth, map_to_odom.compose(truth), follower.counters().map_poses};
}

TEST(FusedMotionController, FollowsAMapFramePathWithOdometryCorrectedBySlamPose) {
  // Odometry's frame is 0.4 m and 0.3 rad away from the map's (drift, or a restart).
  const Pose2 odom_in_map{0.4, -0.2, 0.3};
  const Pose2 start{1.0, 1.0, 0.0};
  const std::vector<Pose2> goals{{2.0, 1.0, 0.0}, {2.0, 2.0, M_PI / 2}};
  const DriveResult r = drive(start, odom_in_map, goals, true);
  EXPECT_GT(r.map_poses_used, 10u);
  EXPECT_LT(distance(r.map_pose, goals.back()), 0.06);
  // Following the odometry alone would have ended ~0.45 m away from the goal.
  EXPECT_GT(distance(r.odometry_pose, goals.back()), 0.3);
}

TEST(FusedMotionController, WithoutSlamPoseTheOdometryFrameIsTheMapFrame) {
  const Pose2 odom_in_map{0.4, -0.2, 0.3};
  const std::vector<Pose2> goals{{1.0, 0.0, 0.0}, {1.0, 1.0, M_PI / 2}};
  // Start at the odometry frame's origin: odometry reads (0, 0, 0).
  const DriveResult r = drive(odom_in_map, odom_in_map, goals, false);
  EXPECT_EQ(r.map_poses_used, 0u);
  EXPECT_LT(distance(r.odometry_pose, goals.back()), 0.06);
}

}  // namespace
}  // namespace botlab
