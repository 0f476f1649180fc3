#pragma once
// Map-frame motion control (a Node, node.hpp), as BotLab's motion controller does it: the
// rotate-translate-rotate controller (RtrController, botlab/control) following CONTROLLER_PATH
// (map frame) with ODOMETRY moved into the map frame by SLAM_POSE (MapFrameCorrection), a command
// on MBOT_MOTOR_COMMAND for every odometry message (100 Hz control on SLAM's accuracy). Used by
// the in-process runner of `botlab explore` (MessageBus) and, over LCM (LcmNodeAdapter), by the
// `motion_controller` program's default fused mode. Time comes from the odometry's utimes. Without a path the command is zero; until the first SLAM pose it is zero too,
// unless `odometry_frame_until_map_pose` takes the odometry frame as the map frame until then
// (a robot without SLAM drives on odometry alone).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/control/map_frame.hpp"
#include "botlab/control/rtr_controller.hpp"
#include "botlab/control/scan_guard.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/nodes/node.hpp"

namespace botlab {

struct PathFollowerNodeOptions {
  std::string odometry_channel = channels::kOdometry;
  std::string map_pose_channel = channels::kSlamPose;
  std::string path_channel = channels::kControllerPath;
  std::string command_channel = channels::kMotorCommand;
  std::string confirm_channel = channels::kMessageConfirm;
  double max_dt_s = 0.1;                     // a longer odometry gap counts as this long for the rate limits
  double history_s = 3.0;                    // odometry kept to meet late SLAM poses
  RtrOptions rtr;                            // intermediate waypoints
  double final_distance_threshold_m = 0.01;  // the last waypoint [m]
  bool odometry_frame_until_map_pose = false;
  // Speed from the clearance (issue 16; with rtr.shape_speed): with a map channel (SLAM_MAP) the
  // forward speed is limited by the distance from the robot, and from a point look_ahead_m ahead
  // of it, to the nearest occupied cell centre of the latest map: slow_speed_mps at or below
  // slow_clearance_m, rising linearly to no limit at fast_clearance_m. Empty: no limit.
  std::string clearance_map_channel;
  double slow_clearance_m = 0.15;
  double fast_clearance_m = 0.3;
  double slow_speed_mps = 0.2;
  double clearance_look_ahead_m = 0.2;
  // Speed from the lidar's own returns (issue 16; with rtr.shape_speed): with a lidar channel
  // (LIDAR) the forward speed is also limited by ScanGuard (botlab/control/scan_guard.hpp), the
  // returns placed in the odometry frame at their rays' times: no map latency, no SLAM error.
  // Empty: no guard.
  std::string lidar_channel;
  ScanGuardOptions scan_guard;
};

// The `motion_controller` program's settings: `rtr` for every waypoint (the last one too), and the
// odometry frame taken as the map frame until the first SLAM pose.
PathFollowerNodeOptions standalone_path_follower_options(const RtrOptions& rtr);

struct PathFollowerCounters {
  uint64_t odometry = 0;
  uint64_t map_poses = 0;
  uint64_t paths = 0;
  uint64_t rejected = 0;  // undecodable, inconsistent or non-finite messages
  uint64_t commands = 0;
};

class PathFollowerNode : public Node {
 public:
  explicit PathFollowerNode(PathFollowerNodeOptions options);

  std::vector<std::string> input_channels() const override {
    std::vector<std::string> channels{options_.odometry_channel, options_.map_pose_channel, options_.path_channel};
    if (!options_.clearance_map_channel.empty()) channels.push_back(options_.clearance_map_channel);
    if (!options_.lidar_channel.empty()) channels.push_back(options_.lidar_channel);
    return channels;
  }
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;

  // The controller in charge now (the final-approach one once it has taken over).
  const RtrController& controller() const { return final_active_ ? final_ : controller_; }
  const MapFrameCorrection& frame() const { return frame_; }
  // The last odometry pose in the map frame, once there is a correction.
  std::optional<Pose2> map_pose() const { return map_pose_; }
  const PathFollowerCounters& counters() const { return counters_; }
  // The clearance speed limit [m/s] at `pose` on the latest map (+infinity without one).
  double clearance_speed_limit(const Pose2& pose) const;
  const ScanGuard& scan_guard() const { return guard_; }

 private:
  PathFollowerNodeOptions options_;
  RtrController controller_;
  RtrController final_;
  bool final_active_ = false;
  Pose2 final_waypoint_;
  MapFrameCorrection frame_;
  std::optional<TimestampUs> last_odometry_us_;
  std::optional<Pose2> map_pose_;
  PathFollowerCounters counters_;
  std::optional<OccupancyGrid> clearance_map_;
  ScanGuard guard_;
  std::optional<Pose2> odometry_pose_;  // the last odometry pose (odometry frame)
  bool add_scan(const std::vector<uint8_t>& data);
  // handle's two larger cases: a new path (confirmed on the confirm channel), and odometry (a
  // motor command toward the path). Each appends what it publishes to `out`.
  void handle_path(const std::string& channel, const std::vector<uint8_t>& data, std::vector<NodeMessage>& out);
  void handle_odometry(const std::vector<uint8_t>& data, std::vector<NodeMessage>& out);
};

}  // namespace botlab
