#include "botlab/nodes/path_follower_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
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
      frame_(options_.history_s),
      guard_(options_.scan_guard) {
  if (!options_.clearance_map_channel.empty()) {
    const bool ok = std::isfinite(options_.slow_clearance_m) && options_.slow_clearance_m >= 0.0 &&
                    std::isfinite(options_.fast_clearance_m) && options_.fast_clearance_m > options_.slow_clearance_m &&
                    std::isfinite(options_.slow_speed_mps) && options_.slow_speed_mps > 0.0 &&
                    std::isfinite(options_.clearance_look_ahead_m) && options_.clearance_look_ahead_m >= 0.0;
    if (!ok) {
      throw std::invalid_argument(
          "PathFollowerNodeOptions: need 0 <= slow_clearance_m < fast_clearance_m, slow_speed_mps > 0, "
          "clearance_look_ahead_m >= 0");
    }
  }
}

double PathFollowerNode::clearance_speed_limit(const Pose2& pose) const {
  constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  if (!clearance_map_) return kNoLimit;
  const OccupancyGrid& map = *clearance_map_;
  const double fast = options_.fast_clearance_m;
  const int reach = static_cast<int>(std::ceil(fast / map.meters_per_cell()));
  double nearest = fast;
  const Point2 ahead{pose.x + options_.clearance_look_ahead_m * std::cos(pose.theta),
                     pose.y + options_.clearance_look_ahead_m * std::sin(pose.theta)};
  for (const Point2 p : {Point2{pose.x, pose.y}, ahead}) {
    const CellIndex c = map.world_to_cell(p);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (!map.contains(n) || map.log_odds(n) <= 0) continue;
        const Point2 q = map.cell_center(n);
        nearest = std::min(nearest, std::hypot(q.x - p.x, q.y - p.y));
      }
    }
  }
  if (nearest >= fast) return kNoLimit;
  const double slow = options_.slow_clearance_m;
  const double f = std::clamp((nearest - slow) / std::max(fast - slow, 1e-9), 0.0, 1.0);
  return options_.slow_speed_mps + f * (options_.rtr.limits.max_v_mps - options_.slow_speed_mps);
}

// A scan's returns within the guard's keep range, each at the odometry pose of its ray's time
// (BotLab's clockwise angles: a ray points along pose.theta - theta); false for a bad message.
bool PathFollowerNode::add_scan(const std::vector<uint8_t>& data) {
  const auto msg = decode_message<lcmtypes::lidar_t>(data);
  if (!msg || msg->num_ranges < 0 || static_cast<std::size_t>(msg->num_ranges) != msg->ranges.size() ||
      msg->thetas.size() != msg->ranges.size() || msg->times.size() != msg->ranges.size()) {
    return false;
  }
  std::vector<Point2> points;
  const double keep_m = options_.scan_guard.keep_range_m;
  for (std::size_t i = 0; i < msg->ranges.size(); ++i) {
    const double r = msg->ranges[i];
    if (!(r > 0.0) || r > keep_m || !std::isfinite(msg->thetas[i])) continue;
    const std::optional<Pose2> at = frame_.odometry_at(msg->times[i]);
    if (!at) continue;
    const double a = at->theta - msg->thetas[i];
    points.push_back({at->x + r * std::cos(a), at->y + r * std::sin(a)});
  }
  guard_.add_scan(msg->utime, points);
  return true;
}

std::vector<NodeMessage> PathFollowerNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                  TimestampUs) {
  std::vector<NodeMessage> out;
  if (channel == options_.path_channel) {
    handle_path(channel, data, out);
  } else if (!options_.clearance_map_channel.empty() && channel == options_.clearance_map_channel) {
    const auto msg = decode_message<lcmtypes::occupancy_grid_t>(data);
    std::optional<OccupancyGrid> grid;
    if (msg) grid = grid_from_message(*msg);
    if (!grid) {
      ++counters_.rejected;
      return out;
    }
    clearance_map_ = std::move(*grid);
  } else if (!options_.lidar_channel.empty() && channel == options_.lidar_channel) {
    if (!add_scan(data)) ++counters_.rejected;
  } else if (channel == options_.map_pose_channel) {
    const auto msg = decode_message<lcmtypes::pose_xyt_t>(data);
    if (!msg || !frame_.add_map_pose({msg->utime, {msg->x, msg->y, msg->theta}})) {
      ++counters_.rejected;
      return out;
    }
    ++counters_.map_poses;
  } else if (channel == options_.odometry_channel) {
    handle_odometry(data, out);
  }
  return out;
}

void PathFollowerNode::handle_path(const std::string& channel, const std::vector<uint8_t>& data,
                                   std::vector<NodeMessage>& out) {
  const auto msg = decode_message<lcmtypes::robot_path_t>(data);
  if (!msg || msg->path_length < 0 || static_cast<std::size_t>(msg->path_length) != msg->path.size()) {
    ++counters_.rejected;
    return;
  }
  std::vector<Pose2> waypoints;
  for (const auto& p : msg->path) waypoints.push_back({p.x, p.y, p.theta});
  if (!controller_.set_path(waypoints, map_pose_.value_or(Pose2{}))) {
    ++counters_.rejected;
    return;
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
}

void PathFollowerNode::handle_odometry(const std::vector<uint8_t>& data, std::vector<NodeMessage>& out) {
  const auto msg = decode_message<lcmtypes::odometry_t>(data);
  if (!msg || (last_odometry_us_ && msg->utime < *last_odometry_us_) ||
      !frame_.add_odometry({msg->utime, {msg->x, msg->y, msg->theta}})) {
    ++counters_.rejected;
    return;
  }
  ++counters_.odometry;
  double dt_s = options_.max_dt_s;
  if (last_odometry_us_) dt_s = std::min(options_.max_dt_s, us_to_seconds(msg->utime - *last_odometry_us_));
  last_odometry_us_ = msg->utime;
  odometry_pose_ = Pose2{msg->x, msg->y, msg->theta};
  map_pose_ = frame_.to_map({msg->x, msg->y, msg->theta});
  if (!map_pose_ && options_.odometry_frame_until_map_pose) map_pose_ = Pose2{msg->x, msg->y, msg->theta};
  if (dt_s <= 0.0) return;
  VelocityCommand cmd;
  if (map_pose_) {
    // Hand the last waypoint to the final-approach controller once it is the target.
    if (!final_active_ && controller_.num_waypoints() > 0 && controller_.phase() != RtrPhase::kIdle &&
        controller_.target_index() + 1 >= controller_.num_waypoints()) {
      final_.set_path({final_waypoint_}, *map_pose_);
      final_active_ = true;
    }
    RtrController& active = final_active_ ? final_ : controller_;
    double limit = std::numeric_limits<double>::infinity();
    if (!options_.clearance_map_channel.empty()) limit = clearance_speed_limit(*map_pose_);
    if (!options_.lidar_channel.empty()) limit = std::min(limit, guard_.speed_limit(*odometry_pose_));
    if (!options_.clearance_map_channel.empty() || !options_.lidar_channel.empty()) active.set_speed_limit(limit);
    cmd = active.update(*map_pose_, dt_s);
  }
  lcmtypes::mbot_motor_command_t command;
  command.utime = msg->utime;
  command.trans_v = static_cast<float>(cmd.v_mps);
  command.angular_v = static_cast<float>(cmd.w_radps);
  out.push_back({options_.command_channel, encode_message(command)});
  ++counters_.commands;
}

}  // namespace botlab
