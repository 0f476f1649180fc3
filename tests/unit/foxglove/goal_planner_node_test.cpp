// GoalPlannerNode: a goal becomes a collision-free path from the robot to the goal on the latest
// map; goals it cannot plan are counted with the reason, never published.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/goal_planner_node.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {
namespace {

// A 3 m x 2 m room (0.05 m cells) with walls around it and a wall across the middle with a gap
// at its top: free -100, walls 100.
OccupancyGrid room() {
  OccupancyGrid g(60, 40, 0.05, {0.0, 0.0});
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 60; ++x) {
      const bool border = x == 0 || y == 0 || x == 59 || y == 39;
      const bool middle = x == 30 && y < 28;
      g.set_log_odds({x, y}, border || middle ? 100 : -100);
    }
  }
  return g;
}

std::vector<uint8_t> pose(double x, double y, double theta, int64_t utime = 1) {
  lcmtypes::pose_xyt_t p{};
  p.utime = utime;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.theta = static_cast<float>(theta);
  return encode_message(p);
}

TEST(GoalPlannerNode, AGoalBecomesACollisionFreePathFromTheRobotAroundTheWall) {
  GoalPlannerNode node{GoalPlannerNodeOptions{}};
  const OccupancyGrid map = room();
  EXPECT_TRUE(node.handle("SLAM_MAP", encode_message(to_grid_message(map, 5)), 10).empty());
  EXPECT_TRUE(node.handle("SLAM_POSE", pose(0.5, 0.5, 0.3), 11).empty());
  const auto out = node.handle("GOAL_POSE", pose(2.5, 0.5, 0.0), 12);
  ASSERT_EQ(out.size(), 1u) << node.counters().last_status;
  EXPECT_EQ(out[0].channel, "CONTROLLER_PATH");
  const auto path = decode_message<lcmtypes::robot_path_t>(out[0].data);
  ASSERT_TRUE(path);
  ASSERT_GE(path->path_length, 3) << "the wall is in the way of a straight line";
  EXPECT_EQ(path->utime, 12);
  EXPECT_NEAR(path->path.front().x, 0.5, 1e-6);
  EXPECT_NEAR(path->path.front().theta, 0.3, 1e-6);  // the first waypoint keeps the robot's heading
  EXPECT_NEAR(path->path.back().x, 2.5, 0.05);
  EXPECT_NEAR(path->path.back().y, 0.5, 0.05);
  // Every segment, sampled every 1 cm, keeps more than the 0.1 m radius from every wall cell.
  for (int i = 1; i < path->path_length; ++i) {
    const auto& a = path->path[i - 1];
    const auto& b = path->path[i];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    for (double s = 0; s <= length; s += 0.01) {
      const double x = a.x + (b.x - a.x) * s / length, y = a.y + (b.y - a.y) * s / length;
      double nearest = 1e9;
      for (int cy = 0; cy < map.height(); ++cy) {
        for (int cx = 0; cx < map.width(); ++cx) {
          if (map.log_odds({cx, cy}) <= 0) continue;
          const Point2 c = map.cell_center({cx, cy});
          nearest = std::min(nearest, std::hypot(c.x - x, c.y - y));
        }
      }
      EXPECT_GT(nearest, 0.1 - 1e-6) << "segment " << i << " at (" << x << ", " << y << ")";
    }
  }
  EXPECT_EQ(node.counters().planned, 1u);
}

TEST(GoalPlannerNode, GoalsItCannotPlanAreCountedWithTheReason) {
  GoalPlannerNode node{GoalPlannerNodeOptions{}};
  EXPECT_TRUE(node.handle("GOAL_POSE", pose(1.0, 1.0, 0.0), 1).empty());
  EXPECT_NE(node.counters().last_status.find("no SLAM_MAP yet"), std::string::npos) << node.counters().last_status;
  node.handle("SLAM_MAP", encode_message(to_grid_message(room(), 5)), 2);
  EXPECT_TRUE(node.handle("GOAL_POSE", pose(1.0, 1.0, 0.0), 3).empty());
  EXPECT_NE(node.counters().last_status.find("no SLAM_POSE yet"), std::string::npos);
  node.handle("SLAM_POSE", pose(0.5, 0.5, 0.0), 4);
  EXPECT_TRUE(node.handle("GOAL_POSE", pose(1.52, 0.5, 0.0), 5).empty());  // on the wall
  EXPECT_NE(node.counters().last_status.find("goal_not_traversable"), std::string::npos) << node.counters().last_status;
  EXPECT_TRUE(node.handle("GOAL_POSE", pose(9.0, 0.5, 0.0), 6).empty());  // off the map
  EXPECT_NE(node.counters().last_status.find("goal_outside_map"), std::string::npos) << node.counters().last_status;
  EXPECT_TRUE(node.handle("GOAL_POSE", pose(NAN, 0.5, 0.0), 7).empty());
  EXPECT_TRUE(node.handle("GOAL_POSE", {1, 2, 3}, 8).empty());
  EXPECT_EQ(node.counters().goals, 4u);
  EXPECT_EQ(node.counters().not_planned, 4u);
  EXPECT_EQ(node.counters().rejected, 2u);
  EXPECT_EQ(node.counters().planned, 0u);
}

TEST(GoalPlannerNode, BadOptionsAreErrors) {
  GoalPlannerNodeOptions o;
  o.goal_channel = "SLAM_POSE";
  EXPECT_THROW(GoalPlannerNode{o}, std::invalid_argument);
  o = {};
  o.astar.robot_radius_m = -1;
  EXPECT_THROW(GoalPlannerNode{o}, std::invalid_argument);
  o = {};
  o.distances.obstacle_min_log_odds = 500;
  EXPECT_THROW(GoalPlannerNode{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab
