// A goal click becomes an A* path published on CONTROLLER_PATH (in-process memq://, no network).
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "botlab/viewer/lcm/goal_sender.hpp"
#include "synthetic_log.hpp"

namespace botlab::viewer {
namespace {

using test::SyntheticLog;

struct PathReceiver {
  std::vector<lcmtypes::robot_path_t> paths;
  void on_path(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::robot_path_t* msg) {
    paths.push_back(*msg);
  }
};

// Publishes on the test's LCM, as botgui does on its live one.
GoalPublisher publisher(lcm::LCM& lcm) {
  return [&lcm](const NodeMessage& m) {
    return lcm.publish(m.channel, m.data.data(), static_cast<unsigned int>(m.data.size())) == 0;
  };
}

Scene room_with_robot() {
  Scene s;
  s.map = SyntheticLog::full_map();
  s.map_version = 1;
  s.pose(PoseSource::kSlam).add({1, {-0.5, 0.0, 0.3}}, {});
  return s;
}

TEST(GoalSender, PublishesThePlannedPathOnThePathChannel) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  PathReceiver rx;
  lcm.subscribe("CONTROLLER_PATH", &PathReceiver::on_path, &rx);
  MapLayers layers;
  planning::AstarPlanner planner;
  const GoalOutcome out =
      send_goal(room_with_robot(), layers, planner, {0.5, 0.5}, publisher(lcm), "CONTROLLER_PATH", 77);
  ASSERT_TRUE(out.sent) << out.status;
  EXPECT_NE(out.status.find("goal (0.50, 0.50): "), std::string::npos) << out.status;
  EXPECT_NE(out.status.find("sent on CONTROLLER_PATH"), std::string::npos) << out.status;
  ASSERT_GT(lcm.handleTimeout(1000), 0);
  ASSERT_EQ(rx.paths.size(), 1u);
  const lcmtypes::robot_path_t& msg = rx.paths[0];
  EXPECT_EQ(msg.utime, 77);
  ASSERT_EQ(msg.path_length, static_cast<int32_t>(out.path.size()));
  ASSERT_GE(msg.path.size(), 2u);
  EXPECT_NEAR(msg.path.front().x, -0.5, 1e-6);  // from the robot ...
  EXPECT_NEAR(msg.path.front().theta, 0.3, 1e-6);
  EXPECT_NEAR(msg.path.back().x, 0.5, 1e-6);  // ... to the goal
  EXPECT_NEAR(msg.path.back().y, 0.5, 1e-6);
}

TEST(GoalSender, GoalsThatCannotBePlannedAreNotSent) {
  lcm::LCM lcm("memq://");
  PathReceiver rx;
  lcm.subscribe("CONTROLLER_PATH", &PathReceiver::on_path, &rx);
  MapLayers layers;
  planning::AstarPlanner planner;
  Scene no_map = room_with_robot();
  no_map.map.reset();
  EXPECT_EQ(send_goal(no_map, layers, planner, {0.5, 0.5}, publisher(lcm), "CONTROLLER_PATH", 1).status,
            "goal (0.50, 0.50) ignored: no map yet");
  Scene no_pose;
  no_pose.map = SyntheticLog::full_map();
  EXPECT_EQ(send_goal(no_pose, layers, planner, {0.5, 0.5}, publisher(lcm), "CONTROLLER_PATH", 1).status,
            "goal (0.50, 0.50) ignored: no robot pose yet");
  // Inside the box obstacle (cells x 6..9, y 4..7).
  const GoalOutcome wall =
      send_goal(room_with_robot(), layers, planner, {-0.6, -0.7}, publisher(lcm), "CONTROLLER_PATH", 1);
  EXPECT_EQ(wall.status, "goal (-0.60, -0.70): no path (goal_not_traversable)");
  EXPECT_TRUE(wall.path.empty());
  EXPECT_FALSE(wall.sent);
  EXPECT_EQ(lcm.handleTimeout(50), 0);
  EXPECT_TRUE(rx.paths.empty());
  // Log playback: planned and shown, not sent.
  const GoalOutcome offline = send_goal(room_with_robot(), layers, planner, {0.5, 0.5}, {}, "CONTROLLER_PATH", 1);
  EXPECT_FALSE(offline.sent);
  EXPECT_FALSE(offline.path.empty());
  EXPECT_NE(offline.status.find("(log playback: not sent)"), std::string::npos) << offline.status;
}

}  // namespace
}  // namespace botlab::viewer
