#pragma once
// A click on the map becomes a path, as in BotLab's botgui: A* (botlab/planning) on the current
// map's obstacle distance grid from the robot's current pose to the clicked point.
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::viewer {

struct GoalPlan {
  planning::PlanStatus status = planning::PlanStatus::kNoPath;
  // Waypoints start, ..., goal. The first keeps the robot's heading; every later one faces
  // along the segment arriving at it (what the motion controller turns to). Empty on failure.
  std::vector<Pose2> path;
  double length_m = 0.0;  // length of the waypoint polyline [m]

  bool found() const { return status == planning::PlanStatus::kPathFound; }
};

// Plans with `planner` (its options: robot radius, obstacle cost) on `distances`. Expected
// failures (goal off the map or in an obstacle, no path) are the status, never thrown.
GoalPlan plan_goal_path(const planning::DistanceGrid& distances, const Pose2& start, Point2 goal,
                        planning::AstarPlanner& planner);

}  // namespace botlab::viewer
