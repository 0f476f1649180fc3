#pragma once
// The motion controller node (a Node, node.hpp) of `motion_controller --pose-channel`: follows
// robot_path_t on CONTROLLER_PATH with the RTR controller, using poses from one pose channel
// (ODOMETRY, or SLAM_POSE), and publishes MBOT_MOTOR_COMMAND on every pose. Paths are
// acknowledged on MSG_CONFIRM. Time comes from the pose messages' utime, so the node runs the
// same on a live robot, in one process on simulated time, or on a log.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "botlab/control/rtr_controller.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/nodes/node.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab {

struct MotionControllerNodeOptions {
  std::string pose_channel = channels::kOdometry;
  std::string path_channel = channels::kControllerPath;
  std::string command_channel = channels::kMotorCommand;
  std::string confirm_channel = channels::kMessageConfirm;
  // A pose gap longer than this is a restart: the rate limits treat it as this long.
  double max_dt_s = 0.1;
  RtrOptions rtr;
};

struct MotionControllerStats {
  uint64_t poses = 0;
  uint64_t paths = 0;
  uint64_t rejected_paths = 0;  // undecodable, inconsistent path_length or non-finite waypoints
  uint64_t rejected_poses = 0;  // undecodable, non-finite, or utime going backwards
  uint64_t commands = 0;
};

class MotionControllerNode : public Node {
 public:
  explicit MotionControllerNode(MotionControllerNodeOptions options);

  std::vector<std::string> input_channels() const override { return {options_.path_channel, options_.pose_channel}; }
  std::vector<NodeMessage> handle(const std::string& channel, const std::vector<uint8_t>& data,
                                  TimestampUs receive_time_us) override;

  const MotionControllerStats& stats() const { return stats_; }
  RtrPhase phase() const { return controller_.phase(); }
  const RtrController& controller() const { return controller_; }

 private:
  void on_path(const std::string& channel, const std::vector<uint8_t>& data, std::vector<NodeMessage>& out);
  void on_pose(const std::vector<uint8_t>& data, std::vector<NodeMessage>& out);

  MotionControllerNodeOptions options_;
  RtrController controller_;
  std::optional<lcmtypes::pose_xyt_t> last_pose_;
  MotionControllerStats stats_;
};

}  // namespace botlab
