// The exploration node's message edge and the runner's in-process bus.
#include <gtest/gtest.h>

#include <cmath>

#include "ascii_grid.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/exploration_node.hpp"
#include "botlab/nodes/message_bus.hpp"
#include "botlab/nodes/path_follower_node.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "tests/support/node_messages.hpp"

namespace botlab {
namespace {

using explore::test::box_grid;
using explore::test::fill_rect;

using test::find_message;
using test::odometry_bytes;
using test::pose_bytes;

TEST(ExplorationNode, PublishesPathsAndBotLabStatusCodes) {
  ExplorationNodeOptions o;
  o.team_number = 7;
  ExplorationNode node(o, {});
  EXPECT_TRUE(node.handle(channels::kSlamPose, pose_bytes(100, {0.5, 1.0, 0.0}), /*receive_time_us=*/0).empty());
  OccupancyGrid map = box_grid(60, 40, -100, true);
  fill_rect(map, 41, 1, 58, 38, 0);
  auto out = node.handle(channels::kSlamMap, encode_message(to_grid_message(map, 200)), /*receive_time_us=*/0);
  const NodeMessage* path = find_message(out, channels::kControllerPath);
  const NodeMessage* status = find_message(out, channels::kExplorationStatus);
  ASSERT_TRUE(path);
  ASSERT_TRUE(status);
  const auto p = decode_message<lcmtypes::robot_path_t>(path->data);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->utime, 200);
  EXPECT_EQ(p->path_length, static_cast<int32_t>(p->path.size()));
  EXPECT_GE(p->path_length, 2);
  const auto s = decode_message<lcmtypes::exploration_status_t>(status->data);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->team_number, 7);
  EXPECT_EQ(s->state, lcmtypes::exploration_status_t::STATE_EXPLORING_MAP);
  EXPECT_EQ(s->status, lcmtypes::exploration_status_t::STATUS_IN_PROGRESS);
  // The frontier tour: the one target, then home (the first pose).
  const NodeMessage* tour = find_message(out, channels::kExplorationTour);
  ASSERT_TRUE(tour);
  const auto tm = decode_message<lcmtypes::robot_path_t>(tour->data);
  ASSERT_TRUE(tm);
  ASSERT_EQ(tm->path_length, 2);
  EXPECT_NEAR(tm->path[1].x, 0.5, 1e-6);
  EXPECT_NEAR(tm->path[1].y, 1.0, 1e-6);
  EXPECT_EQ(node.counters().tours_published, 1u);
  EXPECT_EQ(botlab_state_code(explore::ExplorationState::kCompleted), 3);
  EXPECT_EQ(botlab_status_code(explore::ExplorationState::kCompleted), 1);
  EXPECT_EQ(botlab_state_code(explore::ExplorationState::kFailed), 4);
  EXPECT_EQ(botlab_status_code(explore::ExplorationState::kFailed), 2);

  // Garbage and inconsistent maps are counted and change nothing.
  EXPECT_TRUE(node.handle(channels::kSlamMap, {1, 2, 3}, /*receive_time_us=*/0).empty());
  lcmtypes::occupancy_grid_t bad = to_grid_message(map, 300);
  bad.num_cells = 5;
  bad.cells.resize(5);
  EXPECT_TRUE(node.handle(channels::kSlamMap, encode_message(bad), /*receive_time_us=*/0).empty());
  EXPECT_EQ(node.counters().undecodable, 1u);
  EXPECT_EQ(node.counters().inconsistent_maps, 1u);
  EXPECT_TRUE(node.handle("OTHER", {}, /*receive_time_us=*/0).empty());
}

TEST(PathFollowerNode, DrivesInTheMapFrameOnlyOnceItHasASlamPose) {
  PathFollowerNode follower({});
  lcmtypes::robot_path_t path{};
  path.utime = 0;
  path.path.push_back(to_pose_message({0, {1.0, 0.0, 0.0}}));
  path.path.push_back(to_pose_message({0, {2.0, 0.0, 0.0}}));
  path.path_length = 2;
  const auto confirm = follower.handle(channels::kControllerPath, encode_message(path), /*receive_time_us=*/0);
  ASSERT_EQ(confirm.size(), 1u);
  EXPECT_EQ(confirm[0].channel, channels::kMessageConfirm);
  auto out = follower.handle(channels::kOdometry, odometry_bytes(10000, {0.0, 0.0, 0.0}), /*receive_time_us=*/0);
  ASSERT_EQ(out.size(), 1u);
  auto c = decode_message<lcmtypes::mbot_motor_command_t>(out[0].data);
  EXPECT_EQ(c->trans_v, 0.0f);  // no SLAM pose yet: no map-frame pose, stand still
  EXPECT_TRUE(follower.handle(channels::kSlamPose, pose_bytes(10000, {1.0, 0.0, 0.0}), /*receive_time_us=*/0).empty());
  out = follower.handle(channels::kOdometry, odometry_bytes(20000, {0.0, 0.0, 0.0}), /*receive_time_us=*/0);
  ASSERT_TRUE(follower.map_pose());
  EXPECT_NEAR(follower.map_pose()->x, 1.0, 1e-6);  // odometry 0 is map x = 1
  EXPECT_EQ(follower.counters().paths, 1u);
  EXPECT_EQ(follower.counters().commands, 2u);
}

TEST(MessageBus, DeliversInOrderToSinksAndSubscribersIncludingReplies) {
  MessageBus bus;
  std::vector<std::string> seen;
  bus.add_sink([&](TimestampUs t, const std::string& ch, const std::vector<uint8_t>&) {
    seen.push_back(ch + "@" + std::to_string(t));
  });
  bus.subscribe("A", [](TimestampUs, const std::string&, const std::vector<uint8_t>&) {
    return std::vector<NodeMessage>{{"B", {}}, {"C", {}}};
  });
  bus.subscribe("B", [](TimestampUs, const std::string&, const std::vector<uint8_t>&) {
    return std::vector<NodeMessage>{{"D", {}}};
  });
  bus.publish(5, "A", {});
  EXPECT_EQ(seen, (std::vector<std::string>{"A@5", "B@5", "C@5", "D@5"}));
  EXPECT_EQ(bus.delivered(), 4u);
  bus.subscribe("E", [](TimestampUs, const std::string&, const std::vector<uint8_t>&) -> std::vector<NodeMessage> {
    throw std::runtime_error("boom");
  });
  EXPECT_THROW(bus.publish(6, "E", {}), std::runtime_error);
  bus.publish(7, "C", {});  // still usable
  EXPECT_EQ(seen.back(), "C@7");
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

TEST(PathFollowerNode, PassesIntermediateWaypointsLooselyAndEndsOnTheLastOneTightly) {
  // An ideal unicycle driven by the follower's commands; odometry equals the map frame (the
  // SLAM pose says so once at the start).
  PathFollowerNodeOptions o;
  o.rtr.kd = 1.5;
  o.rtr.kw = 2.5;
  o.final_distance_threshold_m = 0.01;
  PathFollowerNode follower(o);
  Pose2 pose;
  TimestampUs t = 0;
  follower.handle(channels::kOdometry, odometry_bytes(t, pose), /*receive_time_us=*/0);
  follower.handle(channels::kSlamPose, pose_bytes(t, {0.0, 0.0, 0.0}), /*receive_time_us=*/0);
  lcmtypes::robot_path_t path{};
  for (const Pose2& w : {Pose2{0, 0, 0}, Pose2{1, 0, 0}, Pose2{1, 1, kPi / 2}, Pose2{0.5, 1.5, 2.36}}) {
    path.path.push_back(to_pose_message({0, w}));
  }
  path.path_length = 4;
  follower.handle(channels::kControllerPath, encode_message(path), /*receive_time_us=*/0);
  double closest_to_corner = 1e9;
  for (int i = 0; i < 6000 && follower.controller().phase() != RtrPhase::kDone; ++i) {
    t += 10000;
    const auto out = follower.handle(channels::kOdometry, odometry_bytes(t, pose), /*receive_time_us=*/0);
    ASSERT_EQ(out.size(), 1u);
    const auto c = decode_message<lcmtypes::mbot_motor_command_t>(out[0].data);
    const double dt = 0.01;
    const double th = pose.theta + c->angular_v * dt / 2;
    pose = {pose.x + c->trans_v * dt * std::cos(th), pose.y + c->trans_v * dt * std::sin(th),
            wrap_angle(pose.theta + c->angular_v * dt)};
    closest_to_corner = std::min(closest_to_corner, std::hypot(pose.x - 1.0, pose.y));
  }
  EXPECT_EQ(follower.controller().phase(), RtrPhase::kDone);
  EXPECT_LT(std::hypot(pose.x - 0.5, pose.y - 1.5), 0.0101);
  EXPECT_LT(closest_to_corner, 0.0501);  // intermediate: BotLab's 0.05 m
}

// Speed from the clearance (clearance_map_channel, with rtr.shape_speed): slow beside a wall of
// the latest map, at the limit in the open.
TEST(PathFollowerNode, DrivesSlowerBesideAWallOfTheMap) {
  PathFollowerNodeOptions o;
  o.rtr.kd = 1.5;
  o.rtr.kw = 2.5;
  o.rtr.shape_speed = true;
  o.clearance_map_channel = channels::kSlamMap;
  PathFollowerNode follower(o);
  ASSERT_EQ(follower.input_channels().size(), 4u);
  // 5 m x 2 m of free floor from (-1, -1); a wall 0.175 m beside the path for 1.5 <= x < 2.5.
  OccupancyGrid map(100, 40, 0.05, {-1.0, -1.0});
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 100; ++x) map.set_log_odds({x, y}, -100);
  }
  for (int x = 50; x < 70; ++x) map.set_log_odds({x, 23}, 100);  // cell centres at y = 0.175 m
  Pose2 pose;
  TimestampUs t = 0;
  follower.handle(channels::kOdometry, odometry_bytes(t, pose), /*receive_time_us=*/0);
  follower.handle(channels::kSlamPose, pose_bytes(t, {0.0, 0.0, 0.0}), /*receive_time_us=*/0);
  follower.handle(channels::kSlamMap, encode_message(to_grid_message(map, t)), /*receive_time_us=*/0);
  lcmtypes::robot_path_t path{};
  for (const Pose2& w : {Pose2{0, 0, 0}, Pose2{3.5, 0, 0}}) path.path.push_back(to_pose_message({0, w}));
  path.path_length = 2;
  follower.handle(channels::kControllerPath, encode_message(path), /*receive_time_us=*/0);
  double open_max = 0.0;
  double beside_max = 0.0;
  for (int i = 0; i < 3000 && follower.controller().phase() != RtrPhase::kDone; ++i) {
    t += 10000;
    const auto out = follower.handle(channels::kOdometry, odometry_bytes(t, pose), /*receive_time_us=*/0);
    ASSERT_EQ(out.size(), 1u);
    const auto c = decode_message<lcmtypes::mbot_motor_command_t>(out[0].data);
    if (pose.x > 0.5 && pose.x < 1.0) open_max = std::max(open_max, static_cast<double>(c->trans_v));
    if (pose.x > 1.6 && pose.x < 2.4) beside_max = std::max(beside_max, static_cast<double>(c->trans_v));
    const double dt = 0.01;
    pose = {pose.x + c->trans_v * dt * std::cos(pose.theta), pose.y + c->trans_v * dt * std::sin(pose.theta),
            wrap_angle(pose.theta + c->angular_v * dt)};
  }
  EXPECT_EQ(follower.controller().phase(), RtrPhase::kDone);
  EXPECT_NEAR(open_max, 0.4, 1e-3);
  // 0.175 m from the wall: 0.2 + (0.175 - 0.15) / (0.3 - 0.15) * (0.4 - 0.2) = 0.233 m/s.
  EXPECT_LT(beside_max, 0.24);
  EXPECT_GT(beside_max, 0.2);
}

}  // namespace
}  // namespace botlab
