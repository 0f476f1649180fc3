// Click-to-goal planning: A* on the map's distance grid from the robot's pose.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/planning/clearance.hpp"
#include "botlab/viewer/goal_path.hpp"

namespace botlab::viewer {
namespace {

// 4 m x 2 m of free space with a wall across the middle that leaves a gap at the top.
OccupancyGrid walled_room() {
  OccupancyGrid map(80, 40, 0.05, {0.0, 0.0});
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 80; ++x) {
      const bool border = x == 0 || y == 0 || x == 79 || y == 39;
      const bool wall = x >= 39 && x <= 40 && y < 28;
      map.set_log_odds({x, y}, static_cast<CellOdds>(border || wall ? 100 : -100));
    }
  }
  return map;
}

TEST(GoalPath, PlansAroundTheWallWithHeadingsAlongTheSegments) {
  const OccupancyGrid map = walled_room();
  const planning::DistanceGrid distances(map);
  planning::AstarPlanner planner;
  const Pose2 start{0.5, 0.5, 1.0};
  const Point2 goal{3.5, 0.5};
  const GoalPlan plan = plan_goal_path(distances, start, goal, planner);
  ASSERT_TRUE(plan.found()) << planning::to_string(plan.status);
  ASSERT_GE(plan.path.size(), 3u);  // it cannot go straight: the wall is in the way
  EXPECT_DOUBLE_EQ(plan.path.front().x, start.x);
  EXPECT_DOUBLE_EQ(plan.path.front().theta, start.theta);  // the first waypoint keeps the robot's heading
  EXPECT_DOUBLE_EQ(plan.path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(plan.path.back().y, goal.y);
  double length = 0.0;
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const Pose2& a = plan.path[i - 1];
    const Pose2& b = plan.path[i];
    EXPECT_NEAR(b.theta, std::atan2(b.y - a.y, b.x - a.x), 1e-12);
    length += std::hypot(b.x - a.x, b.y - a.y);
    // Every waypoint keeps the robot radius from the walls.
    EXPECT_TRUE(planning::point_is_clear(distances, {b.x, b.y}, planner.options().robot_radius_m)) << i;
  }
  EXPECT_NEAR(plan.length_m, length, 1e-9);
  // Through the gap (y > 1.4 + radius at x = 2): at least 2 * hypot(1.5, 1.0) = 3.6 m, not 3 m.
  EXPECT_GT(plan.length_m, 3.55);
}

TEST(GoalPath, ExpectedFailuresAreStatuses) {
  const OccupancyGrid map = walled_room();
  const planning::DistanceGrid distances(map);
  planning::AstarPlanner planner;
  const Pose2 start{0.5, 0.5, 0.0};
  EXPECT_EQ(plan_goal_path(distances, start, {1.99, 0.5}, planner).status, planning::PlanStatus::kGoalNotTraversable);
  EXPECT_EQ(plan_goal_path(distances, start, {9.0, 0.5}, planner).status, planning::PlanStatus::kGoalOutsideMap);
  const GoalPlan none = plan_goal_path(distances, start, {9.0, 0.5}, planner);
  EXPECT_TRUE(none.path.empty());
  EXPECT_EQ(none.length_m, 0.0);
}

}  // namespace
}  // namespace botlab::viewer
