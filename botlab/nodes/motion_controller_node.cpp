#include "botlab/nodes/motion_controller_node.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "botlab/messages/message_types.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {

MotionControllerNode::MotionControllerNode(MotionControllerNodeOptions options)
    : options_(std::move(options)), controller_(options_.rtr) {}

std::vector<NodeMessage> MotionControllerNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                      TimestampUs) {
  std::vector<NodeMessage> out;
  // A path channel that is also the pose channel is read as a path (its type decides nothing).
  if (channel == options_.path_channel) {
    on_path(channel, data, out);
  } else if (channel == options_.pose_channel) {
    on_pose(data, out);
  }
  return out;
}

void MotionControllerNode::on_path(const std::string& channel, const std::vector<uint8_t>& data,
                                   std::vector<NodeMessage>& out) {
  const auto msg = decode_message<lcmtypes::robot_path_t>(data);
  std::vector<Pose2> waypoints;
  bool ok = msg && msg->path_length >= 0 && static_cast<std::size_t>(msg->path_length) == msg->path.size();
  if (ok) {
    for (const auto& p : msg->path) waypoints.push_back({p.x, p.y, p.theta});
  }
  const Pose2 here = last_pose_ ? Pose2{last_pose_->x, last_pose_->y, last_pose_->theta} : Pose2{};
  ok = ok && controller_.set_path(waypoints, here);
  if (!ok) {
    ++stats_.rejected_paths;
    return;
  }
  ++stats_.paths;
  lcmtypes::message_received_t confirm;
  confirm.utime = last_pose_ ? last_pose_->utime : msg->utime;
  confirm.creation_time = msg->utime;
  confirm.channel = channel;
  out.push_back({options_.confirm_channel, encode_message(confirm)});
}

void MotionControllerNode::on_pose(const std::vector<uint8_t>& data, std::vector<NodeMessage>& out) {
  const auto msg = decode_message<lcmtypes::pose_xyt_t>(data);
  if (!msg || !std::isfinite(msg->x) || !std::isfinite(msg->y) || !std::isfinite(msg->theta) ||
      (last_pose_ && msg->utime < last_pose_->utime)) {
    ++stats_.rejected_poses;
    return;
  }
  ++stats_.poses;
  double dt_s = options_.max_dt_s;
  if (last_pose_) dt_s = std::min(options_.max_dt_s, 1e-6 * static_cast<double>(msg->utime - last_pose_->utime));
  last_pose_ = *msg;
  if (dt_s <= 0.0) return;  // a repeated timestamp: the command for this instant is out already
  const VelocityCommand cmd = controller_.update({msg->x, msg->y, msg->theta}, dt_s);
  lcmtypes::mbot_motor_command_t command;
  command.utime = msg->utime;
  command.trans_v = static_cast<float>(cmd.v_mps);
  command.angular_v = static_cast<float>(cmd.w_radps);
  out.push_back({options_.command_channel, encode_message(command)});
  ++stats_.commands;
}

}  // namespace botlab
