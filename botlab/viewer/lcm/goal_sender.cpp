#include "botlab/viewer/lcm/goal_sender.hpp"

#include <cstdio>

#include "botlab/messages/message_types.hpp"
#include "botlab/viewer/goal_path.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"

namespace botlab::viewer {

GoalOutcome send_goal(const Scene& scene, MapLayers& layers, planning::AstarPlanner& planner, Point2 goal,
                      const GoalPublisher& publish, const std::string& path_channel, TimestampUs utime_us) {
  GoalOutcome out;
  char where[64];
  std::snprintf(where, sizeof(where), "goal (%.2f, %.2f)", goal.x, goal.y);
  if (!scene.map) {
    out.status = std::string(where) + " ignored: no map yet";
    return out;
  }
  const auto pose = scene.best_pose();
  if (!pose) {
    out.status = std::string(where) + " ignored: no robot pose yet";
    return out;
  }
  layers.update(scene);
  const GoalPlan plan = plan_goal_path(layers.distances(), pose->pose, goal, planner);
  if (!plan.found()) {
    out.status = std::string(where) + ": no path (" + planning::to_string(plan.status) + ")";
    return out;
  }
  out.path = plan.path;
  char what[96];
  std::snprintf(what, sizeof(what), ": %zu waypoints, %.2f m", plan.path.size(), plan.length_m);
  out.status = std::string(where) + what;
  if (publish) {
    out.sent = publish({path_channel, encode_message(to_path_message(plan.path, utime_us))});
    out.status += out.sent ? ", sent on " + path_channel : ", NOT sent: publishing on " + path_channel + " failed";
  } else {
    out.status += " (log playback: not sent)";
  }
  return out;
}

}  // namespace botlab::viewer
