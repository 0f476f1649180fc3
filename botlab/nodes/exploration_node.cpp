#include "botlab/nodes/exploration_node.hpp"

#include <algorithm>

#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {

using explore::ExplorationState;
using Status = lcmtypes::exploration_status_t;

int8_t botlab_state_code(ExplorationState state) {
  switch (state) {
    case ExplorationState::kInitializing: return Status::STATE_INITIALIZING;
    case ExplorationState::kExploringMap: return Status::STATE_EXPLORING_MAP;
    case ExplorationState::kReturningHome: return Status::STATE_RETURNING_HOME;
    case ExplorationState::kCompleted: return Status::STATE_COMPLETED_EXPLORATION;
    case ExplorationState::kFailed: return Status::STATE_FAILED_EXPLORATION;
  }
  return Status::STATE_FAILED_EXPLORATION;
}

int8_t botlab_status_code(ExplorationState state) {
  switch (state) {
    case ExplorationState::kCompleted: return Status::STATUS_COMPLETE;
    case ExplorationState::kFailed: return Status::STATUS_FAILED;
    default: return Status::STATUS_IN_PROGRESS;
  }
}

ExplorationNode::ExplorationNode(ExplorationNodeOptions options, explore::ExplorerOptions explorer_options)
    : options_(std::move(options)), explorer_(std::move(explorer_options)) {}

void ExplorationNode::emit(const explore::ExplorerOutput& out, TimestampUs utime, bool always_status,
                           std::vector<NodeMessage>& messages) {
  if (out.path) {
    lcmtypes::robot_path_t path;
    path.utime = utime;
    for (const Pose2& p : *out.path) path.path.push_back(to_pose_message({utime, p}));
    path.path_length = static_cast<int32_t>(path.path.size());
    messages.push_back({options_.path_channel, encode_message(path)});
    ++counters_.paths_published;
  }
  if (always_status || out.state_changed) {
    Status status;
    status.utime = utime;
    status.team_number = options_.team_number;
    status.state = botlab_state_code(explorer_.state());
    status.status = botlab_status_code(explorer_.state());
    messages.push_back({options_.status_channel, encode_message(status)});
    ++counters_.statuses_published;
  }
  const std::vector<Point2>& tour = explorer_.status().tour;
  const bool tour_changed =
      tour.size() != published_tour_.size() || !std::equal(tour.begin(), tour.end(), published_tour_.begin(),
                                                           [](Point2 a, Point2 b) { return a.x == b.x && a.y == b.y; });
  if (always_status && !options_.tour_channel.empty() && tour_changed) {
    lcmtypes::robot_path_t msg;
    msg.utime = utime;
    for (const Point2& p : tour) msg.path.push_back(to_pose_message({utime, {p.x, p.y, 0.0}}));
    msg.path_length = static_cast<int32_t>(msg.path.size());
    messages.push_back({options_.tour_channel, encode_message(msg)});
    ++counters_.tours_published;
    published_tour_ = tour;
  }
}

std::vector<NodeMessage> ExplorationNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                 TimestampUs) {
  std::vector<NodeMessage> messages;
  if (channel == options_.pose_channel) {
    const auto msg = decode_message<lcmtypes::pose_xyt_t>(data);
    if (!msg) {
      ++counters_.undecodable;
      return messages;
    }
    ++counters_.poses;
    const StampedPose2 pose = from_message(*msg);
    emit(explorer_.on_pose(pose.utime, pose.pose), pose.utime, false, messages);
  } else if (channel == options_.map_channel) {
    const auto msg = decode_message<lcmtypes::occupancy_grid_t>(data);
    if (!msg) {
      ++counters_.undecodable;
      return messages;
    }
    const auto grid = grid_from_message(*msg);
    if (!grid) {
      ++counters_.inconsistent_maps;
      return messages;
    }
    ++counters_.maps;
    emit(explorer_.on_map(msg->utime, *grid), msg->utime, true, messages);
  }
  return messages;
}

}  // namespace botlab
