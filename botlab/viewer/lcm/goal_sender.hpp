#pragma once
// A goal from the user (a click on the map) becomes a path for the motion controller, as in
// BotLab's botgui: A* (plan_goal_path) on the scene's current map from its best pose (SLAM, else
// truth, else odometry), a robot_path_t on the path channel handed to `publish` (botgui's: the
// live LCM) when there is one.
#include <functional>
#include <string>
#include <vector>

#include "botlab/nodes/node.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/viewer/map_layers.hpp"
#include "botlab/viewer/scene.hpp"

namespace botlab::viewer {

struct GoalOutcome {
  std::vector<Pose2> path;  // start, ..., goal; empty when there is none
  bool sent = false;        // published
  std::string status;       // one line for the user: "goal (x, y): N waypoints, L m, sent on CHANNEL" or why not
};

// Publishes a message; false when it could not.
using GoalPublisher = std::function<bool(const NodeMessage& message)>;

// `layers` is updated for the scene first. Publishes only when a path is found and `publish` is
// set (log playback: empty); the message's utime is `utime_us`.
GoalOutcome send_goal(const Scene& scene, MapLayers& layers, planning::AstarPlanner& planner, Point2 goal,
                      const GoalPublisher& publish, const std::string& path_channel, TimestampUs utime_us);

}  // namespace botlab::viewer
