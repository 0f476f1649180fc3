#pragma once
// A goal pose on a channel (GOAL_POSE, pose_xyt_t: what botlab-foxglove puts there from a
// Foxglove client's published goal) becomes a path for the motion controller, as botgui's click
// does: A* (botlab/viewer/goal_path.hpp, botlab/planning) on the latest SLAM_MAP's obstacle
// distances from the latest SLAM_POSE to the goal, published on CONTROLLER_PATH.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/robot_model.hpp"
#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/nodes/node.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab {

struct GoalPlannerNodeOptions {
  std::string map_channel = "SLAM_MAP";
  std::string pose_channel = "SLAM_POSE";
  std::string goal_channel = "GOAL_POSE";
  std::string path_channel = "CONTROLLER_PATH";
  planning::DistanceGridOptions distances;  // BotLab's obstacle rule by default
  // The planner; its radius is the robot's footprint plus clearance (RobotModel), as the explorer plans.
  planning::AstarOptions astar{kMbotClassic.planning_radius_m()};

  // Throws std::invalid_argument naming the field: empty or repeated channel names, bad
  // planner options.
  void check() const;
};

struct GoalPlannerCounters {
  uint64_t maps = 0, poses = 0, goals = 0;
  uint64_t planned = 0;      // a path was published
  uint64_t not_planned = 0;  // no map or pose yet, or A* found none (last_status says why)
  uint64_t rejected = 0;     // messages that did not decode or held non-finite values
  std::string last_status;
};

class GoalPlannerNode : public Node {
 public:
  explicit GoalPlannerNode(GoalPlannerNodeOptions options);  // options.check()

  std::vector<std::string> input_channels() const override;
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;

  const GoalPlannerCounters& counters() const { return counters_; }

 private:
  GoalPlannerNodeOptions options_;
  planning::AstarPlanner planner_;
  std::optional<OccupancyGrid> map_;
  std::optional<planning::DistanceGrid> distances_;  // for map_, computed when a goal needs it
  std::optional<StampedPose2> pose_;
  GoalPlannerCounters counters_;
};

}  // namespace botlab
