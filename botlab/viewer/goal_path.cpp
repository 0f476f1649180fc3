#include "botlab/viewer/goal_path.hpp"

#include <cmath>

namespace botlab::viewer {

GoalPlan plan_goal_path(const planning::DistanceGrid& distances, const Pose2& start, Point2 goal,
                        planning::AstarPlanner& planner) {
  GoalPlan out;
  const planning::PlanResult result = planner.plan(distances, {start.x, start.y}, goal);
  out.status = result.status;
  if (!result.found()) return out;
  out.path.reserve(result.waypoints.size());
  out.path.push_back({result.waypoints.front().x, result.waypoints.front().y, start.theta});
  for (std::size_t i = 1; i < result.waypoints.size(); ++i) {
    const Point2 a = result.waypoints[i - 1], b = result.waypoints[i];
    out.path.push_back({b.x, b.y, std::atan2(b.y - a.y, b.x - a.x)});
    out.length_m += std::hypot(b.x - a.x, b.y - a.y);
  }
  return out;
}

}  // namespace botlab::viewer
