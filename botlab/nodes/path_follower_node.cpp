#include "botlab/nodes/path_follower_node.hpp"

#include <algorithm>
#include <cmath>

#include "botlab/messages/message_types.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace botlab {

namespace {
RtrOptions with_distance_threshold(RtrOptions o, double threshold_m) {
  o.distance_threshold_m = threshold_m;
  return o;
}
}  // namespace

PathFollowerNodeOptions standalone_path_follower_options(const RtrOptions& rtr) {
  PathFollowerNodeOptions o;
  o.rtr = rtr;
  o.final_distance_threshold_m = rtr.distance_threshold_m;
  o.odometry_frame_until_map_pose = true;
  return o;
}

PathFollowerNode::PathFollowerNode(PathFollowerNodeOptions options)
    : options_(std::move(options)),
      controller_(options_.rtr),
      final_(with_distance_threshold(options_.rtr, options_.final_distance_threshold_m)),
      frame_(options_.history_s) {}

std::vector<NodeMessage> PathFollowerNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                  TimestampUs) {
  std::vector<NodeMessage> out;
  if (channel == options_.path_channel) {
    const auto msg = decode_message<lcmtypes::robot_path_t>(data);
    if (!msg || msg->path_length < 0 || static_cast<std::size_t>(msg->path_length) != msg->path.size()) {
      ++counters_.rejected;
      return out;
    }
    std::vector<Pose2> waypoints;
    for (const auto& p : msg->path) waypoints.push_back({p.x, p.y, p.theta});
    if (!controller_.set_path(waypoints, map_pose_.value_or(Pose2{}))) {
      ++counters_.rejected;
      return out;
    }
    final_active_ = false;
    final_.set_path({}, map_pose_.value_or(Pose2{}));
    if (!waypoints.empty()) final_waypoint_ = waypoints.back();
    ++counters_.paths;
    lcmtypes::message_received_t confirm;
    confirm.utime = last_odometry_us_.value_or(msg->utime);
    confirm.creation_time = msg->utime;
    confirm.channel = channel;
    out.push_back({options_.confirm_channel, encode_message(confirm)});
  } else if (channel == options_.map_pose_channel) {
    const auto msg = decode_message<lcmtypes::pose_xyt_t>(data);
    if (!msg || !frame_.add_map_pose({msg->utime, {msg->x, msg->y, msg->theta}})) {
      ++counters_.rejected;
      return out;
    }
    ++counters_.map_poses;
  } else if (channel == options_.odometry_channel) {
    const auto msg = decode_message<lcmtypes::odometry_t>(data);
    if (!msg || (last_odometry_us_ && msg->utime < *last_odometry_us_) ||
        !frame_.add_odometry({msg->utime, {msg->x, msg->y, msg->theta}})) {
      ++counters_.rejected;
      return out;
    }
    ++counters_.odometry;
    double dt_s = options_.max_dt_s;
    if (last_odometry_us_) dt_s = std::min(options_.max_dt_s, us_to_seconds(msg->utime - *last_odometry_us_));
    last_odometry_us_ = msg->utime;
    map_pose_ = frame_.to_map({msg->x, msg->y, msg->theta});
    if (!map_pose_ && options_.odometry_frame_until_map_pose) map_pose_ = Pose2{msg->x, msg->y, msg->theta};
    if (dt_s <= 0.0) return out;
    VelocityCommand cmd;
    if (map_pose_) {
      // Hand the last waypoint to the final-approach controller once it is the target.
      if (!final_active_ && controller_.num_waypoints() > 0 && controller_.phase() != RtrPhase::kIdle &&
          controller_.target_index() + 1 >= controller_.num_waypoints()) {
        final_.set_path({final_waypoint_}, *map_pose_);
        final_active_ = true;
      }
      cmd = final_active_ ? final_.update(*map_pose_, dt_s) : controller_.update(*map_pose_, dt_s);
    }
    lcmtypes::mbot_motor_command_t command;
    command.utime = msg->utime;
    command.trans_v = static_cast<float>(cmd.v_mps);
    command.angular_v = static_cast<float>(cmd.w_radps);
    out.push_back({options_.command_channel, encode_message(command)});
    ++counters_.commands;
  }
  return out;
}

}  // namespace botlab
