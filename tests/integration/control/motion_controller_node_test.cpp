// The motion controller node on an in-process LCM (memq://) through the node layer's live adapter,
// as `motion_controller --pose-channel` runs it: paths in, acknowledgements and motor commands
// out, driving an ideal unicycle on simulated time.
#include <gtest/gtest.h>

#include <cmath>

#include <lcm/lcm-cpp.hpp>

#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/motion_controller_node.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {
namespace {

struct Recorder {
  std::vector<lcmtypes::mbot_motor_command_t> commands;
  std::vector<lcmtypes::message_received_t> confirms;
  void on_command(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_motor_command_t* m) {
    commands.push_back(*m);
  }
  void on_confirm(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::message_received_t* m) {
    confirms.push_back(*m);
  }
};

void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {}
}

lcmtypes::robot_path_t square_path(int64_t utime) {
  lcmtypes::robot_path_t path;
  path.utime = utime;
  const float corners[4][3] = {{1, 0, 1.5708f}, {1, 1, 3.14159f}, {0, 1, -1.5708f}, {0, 0, 0}};
  for (const auto& c : corners) {
    lcmtypes::pose_xyt_t p;
    p.utime = utime;
    p.x = c[0];
    p.y = c[1];
    p.theta = c[2];
    path.path.push_back(p);
  }
  path.path_length = 4;
  return path;
}

TEST(MotionControllerNode, AcknowledgesAPathAndDrivesItToTheEnd) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  MotionControllerNode node({});
  LcmNodeAdapter live(lcm, node);
  Recorder rec;
  lcm.subscribe(channels::kMotorCommand, &Recorder::on_command, &rec);
  lcm.subscribe(channels::kMessageConfirm, &Recorder::on_confirm, &rec);

  const auto path = square_path(42);
  lcm.publish(channels::kControllerPath, &path);
  drain(lcm);
  ASSERT_EQ(rec.confirms.size(), 1u);
  EXPECT_EQ(rec.confirms[0].creation_time, 42);
  EXPECT_EQ(rec.confirms[0].channel, channels::kControllerPath);

  Pose2 pose;
  const int64_t dt_us = 20000;  // ODOMETRY at 50 Hz
  int64_t t = 1'000'000;
  for (int i = 0; i < 120 * 50 && node.phase() != RtrPhase::kDone; ++i, t += dt_us) {
    lcmtypes::pose_xyt_t msg;
    msg.utime = t;
    msg.x = static_cast<float>(pose.x);
    msg.y = static_cast<float>(pose.y);
    msg.theta = static_cast<float>(pose.theta);
    lcm.publish(channels::kOdometry, &msg);
    drain(lcm);
    ASSERT_FALSE(rec.commands.empty());
    const auto& c = rec.commands.back();
    EXPECT_EQ(c.utime, t);
    const double dt = dt_us * 1e-6;
    const double th = pose.theta + c.angular_v * dt / 2;
    pose = {pose.x + c.trans_v * dt * std::cos(th), pose.y + c.trans_v * dt * std::sin(th),
            wrap_angle(pose.theta + c.angular_v * dt)};
  }
  EXPECT_EQ(node.phase(), RtrPhase::kDone);
  EXPECT_LT(distance(pose, {}), 0.06);
  EXPECT_EQ(node.stats().paths, 1u);
  EXPECT_EQ(node.stats().commands, rec.commands.size());
}

TEST(MotionControllerNode, RejectsInconsistentPathsAndBadPoses) {
  lcm::LCM lcm("memq://");
  MotionControllerNode node({});
  LcmNodeAdapter live(lcm, node);
  Recorder rec;
  lcm.subscribe(channels::kMessageConfirm, &Recorder::on_confirm, &rec);
  lcm.subscribe(channels::kMotorCommand, &Recorder::on_command, &rec);
  auto path = square_path(7);
  path.path[2].x = NAN;
  lcm.publish(channels::kControllerPath, &path);
  drain(lcm);
  EXPECT_EQ(node.stats().rejected_paths, 1u);
  EXPECT_TRUE(rec.confirms.empty());

  lcmtypes::pose_xyt_t pose{};
  pose.utime = 100;
  lcm.publish(channels::kOdometry, &pose);
  pose.utime = 50;  // backwards in time
  lcm.publish(channels::kOdometry, &pose);
  pose.utime = 200;
  pose.theta = INFINITY;
  lcm.publish(channels::kOdometry, &pose);
  drain(lcm);
  EXPECT_EQ(node.stats().poses, 1u);
  EXPECT_EQ(node.stats().rejected_poses, 2u);
  ASSERT_EQ(rec.commands.size(), 1u);
  EXPECT_EQ(rec.commands[0].trans_v, 0.0f);  // no path: stand still
}

}  // namespace
}  // namespace botlab
