#include "botlab/nodes/goal_planner_node.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/viewer/goal_path.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {

void GoalPlannerNodeOptions::check() const {
  const std::set<std::string> names{map_channel, pose_channel, goal_channel, path_channel};
  if (map_channel.empty() || pose_channel.empty() || goal_channel.empty() || path_channel.empty())
    throw std::invalid_argument("goal planner: channel names must not be empty");
  if (names.size() != 4) throw std::invalid_argument("goal planner: the map, pose, goal and path channels must differ");
  distances.check();
  planning::AstarPlanner{astar};  // its constructor checks the planner's options
}

GoalPlannerNode::GoalPlannerNode(GoalPlannerNodeOptions options)
    : options_((options.check(), std::move(options))), planner_(options_.astar) {}

std::vector<std::string> GoalPlannerNode::input_channels() const {
  return {options_.map_channel, options_.pose_channel, options_.goal_channel};
}

std::vector<NodeMessage> GoalPlannerNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                 TimestampUs receive_time_us) {
  std::vector<NodeMessage> out;
  if (channel == options_.map_channel) {
    const auto msg = decode_message<lcmtypes::occupancy_grid_t>(data);
    std::optional<OccupancyGrid> grid = msg ? grid_from_message(*msg) : std::nullopt;
    if (!grid) {
      ++counters_.rejected;
      return out;
    }
    ++counters_.maps;
    map_ = std::move(grid);
    distances_.reset();
    return out;
  }
  const auto pose = decode_message<lcmtypes::pose_xyt_t>(data);
  if (!pose || !std::isfinite(pose->x) || !std::isfinite(pose->y) || !std::isfinite(pose->theta)) {
    ++counters_.rejected;
    return out;
  }
  if (channel == options_.pose_channel) {
    ++counters_.poses;
    pose_ = from_message(*pose);
    return out;
  }
  if (channel != options_.goal_channel) return out;
  ++counters_.goals;
  char where[80];
  std::snprintf(where, sizeof(where), "goal (%.2f, %.2f)", pose->x, pose->y);
  if (!map_ || !pose_) {
    ++counters_.not_planned;
    counters_.last_status =
        std::string(where) + ": no " + (map_ ? options_.pose_channel : options_.map_channel) + " yet";
    return out;
  }
  if (!distances_) distances_.emplace(*map_, options_.distances);
  const viewer::GoalPlan plan = viewer::plan_goal_path(*distances_, pose_->pose, {pose->x, pose->y}, planner_);
  if (!plan.found()) {
    ++counters_.not_planned;
    counters_.last_status = std::string(where) + ": no path (" + planning::to_string(plan.status) + ")";
    return out;
  }
  lcmtypes::robot_path_t path{};
  path.utime = receive_time_us;
  path.path_length = static_cast<int32_t>(plan.path.size());
  for (const Pose2& p : plan.path) {
    lcmtypes::pose_xyt_t w{};
    w.utime = receive_time_us;
    w.x = static_cast<float>(p.x);
    w.y = static_cast<float>(p.y);
    w.theta = static_cast<float>(p.theta);
    path.path.push_back(w);
  }
  ++counters_.planned;
  char what[80];
  std::snprintf(what, sizeof(what), ": %zu waypoints, %.2f m", plan.path.size(), plan.length_m);
  counters_.last_status = std::string(where) + what;
  out.push_back({options_.path_channel, encode_message(path)});
  return out;
}

}  // namespace botlab
