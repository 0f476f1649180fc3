#pragma once
// The exploration node (a Node, node.hpp): SLAM_MAP (occupancy_grid_t) and SLAM_POSE (pose_xyt_t)
// in, explore::Explorer in the middle, CONTROLLER_PATH (robot_path_t) and EXPLORATION_STATUS
// (exploration_status_t) out. The LCM program (`exploration --lcm-url`, LcmNodeAdapter) and the
// in-process runner (`botlab explore`, MessageBus) share it. Time comes only from the messages'
// utimes; the receive time is not used.
//
// EXPLORATION_STATUS is published after every map and whenever the state changes (BotLab's
// state and status constants; the failure reason, which the message has no field for, is in
// status() and printed by the program). Outgoing utimes are the utime of the message that
// caused them.
#include <cstdint>
#include <string>
#include <vector>

#include "botlab/explore/explorer.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/nodes/node.hpp"

namespace botlab {

struct ExplorationNodeOptions {
  std::string pose_channel = channels::kSlamPose;
  std::string map_channel = channels::kSlamMap;
  std::string path_channel = channels::kControllerPath;
  std::string status_channel = channels::kExplorationStatus;
  // The explorer's frontier tour (ExplorerStatus::tour: the targets in order, then home) as a
  // robot_path_t, after a map update that changed it; empty: not published.
  std::string tour_channel = channels::kExplorationTour;
  int32_t team_number = 0;
};

struct ExplorationNodeCounters {
  uint64_t poses = 0;
  uint64_t maps = 0;
  uint64_t undecodable = 0;        // bytes that are not the channel's type
  uint64_t inconsistent_maps = 0;  // num_cells != width * height, bad geometry
  uint64_t paths_published = 0;
  uint64_t statuses_published = 0;
  uint64_t tours_published = 0;
};

// BotLab's exploration_status_t codes for a state: state (STATE_*) and status (STATUS_*).
int8_t botlab_state_code(explore::ExplorationState state);
int8_t botlab_status_code(explore::ExplorationState state);

class ExplorationNode : public Node {
 public:
  ExplorationNode(ExplorationNodeOptions options, explore::ExplorerOptions explorer_options);

  std::vector<std::string> input_channels() const override { return {options_.pose_channel, options_.map_channel}; }
  // One received message; returns what to publish now. Other channels are ignored.
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;

  const explore::Explorer& explorer() const { return explorer_; }
  const ExplorationNodeCounters& counters() const { return counters_; }
  const ExplorationNodeOptions& options() const { return options_; }

 private:
  void emit(const explore::ExplorerOutput& out, TimestampUs utime, bool always_status,
            std::vector<NodeMessage>& messages);

  ExplorationNodeOptions options_;
  explore::Explorer explorer_;
  ExplorationNodeCounters counters_;
  std::vector<Point2> published_tour_;
};

}  // namespace botlab
