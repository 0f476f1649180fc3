#include "botlab/nodes/slam_node.hpp"

#include <algorithm>

#include "botlab/common/statistics.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab {

namespace {

constexpr std::size_t kOffsetWindow = 101;

lcmtypes::pose_xyt_t pose_message(TimestampUs utime, const Pose2& p) { return to_pose_message({utime, p}); }

}  // namespace

SlamNode::SlamNode(SlamNodeOptions options, slam::SlamOptions slam_options, std::optional<OccupancyGrid> prior_map)
    : options_(std::move(options)), core_(std::move(slam_options), std::move(prior_map)), gyro_(options_.gyro) {}

std::optional<TimestampUs> SlamNode::lidar_offset_us() const {
  if (fixed_offset_us_) return fixed_offset_us_;
  return median_us({recent_offsets_us_.begin(), recent_offsets_us_.end()});
}

std::vector<std::string> SlamNode::input_channels() const {
  const SlamChannels& ch = options_.channels;
  if (core_.options().mode == slam::SlamMode::kMappingOnly) return {ch.lidar, ch.reference};
  std::vector<std::string> channels{ch.lidar, ch.odometry};
  if (options_.use_gyro) channels.push_back(options_.imu_channel);
  return channels;
}

std::vector<NodeMessage> SlamNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                          TimestampUs receive_time_us) {
  const SlamChannels& ch = options_.channels;
  const slam::SlamMode mode = core_.options().mode;
  if (channel == ch.lidar) {
    const auto msg = decode_message<lcmtypes::lidar_t>(data);
    if (!msg) {
      ++counters_.lidar_undecodable;
      return publish({});
    }
    recent_offsets_us_.push_back(receive_time_us - msg->utime);
    if (recent_offsets_us_.size() > kOffsetWindow) recent_offsets_us_.pop_front();
    auto scan = scan_from_message(*msg, options_.lidar_convention);
    if (!scan) {
      ++counters_.lidar_inconsistent;
      return publish({});
    }
    return publish(core_.add_scan(std::move(*scan)));
  }
  if (mode == slam::SlamMode::kMappingOnly && channel == ch.reference) {
    const auto msg = decode_message<lcmtypes::pose_xyt_t>(data);
    if (!msg) {
      ++counters_.reference_undecodable;
      return publish({});
    }
    StampedPose2 pose = from_message(*msg);
    if (options_.reference_on_log_clock) {
      const auto offset = lidar_offset_us();
      if (!offset) {
        ++counters_.reference_before_offset;
        return publish({});
      }
      pose.utime -= *offset;
    }
    return publish(core_.add_reference_pose(pose));
  }
  if (mode != slam::SlamMode::kMappingOnly && channel == ch.odometry) {
    const auto msg = decode_message<lcmtypes::odometry_t>(data);
    if (!msg) {
      ++counters_.odometry_undecodable;
      return publish({});
    }
    const StampedPose2 odometry{msg->utime, {msg->x, msg->y, msg->theta}};
    if (!options_.use_gyro) return publish(core_.add_odometry(odometry));
    return publish(add_odometry(gyro_.add_odometry(odometry)));
  }
  if (mode != slam::SlamMode::kMappingOnly && options_.use_gyro && channel == options_.imu_channel) {
    const auto msg = decode_message<lcmtypes::mbot_imu_t>(data);
    if (!msg) {
      ++counters_.imu_undecodable;
      return publish({});
    }
    constexpr double kRadPerDeg = kPi / 180.0;  // mbot_imu_t gyro is in deg/s
    return publish(add_odometry(gyro_.add_gyro(msg->utime, msg->gyro[2] * kRadPerDeg)));
  }
  return publish({});
}

std::vector<slam::ScanOutcome> SlamNode::add_odometry(const std::vector<StampedPose2>& poses) {
  std::vector<slam::ScanOutcome> outcomes;
  for (const StampedPose2& p : poses) {
    std::vector<slam::ScanOutcome> more = core_.add_odometry(p);
    outcomes.insert(outcomes.end(), more.begin(), more.end());
  }
  return outcomes;
}

std::vector<NodeMessage> SlamNode::finish() {
  std::vector<slam::ScanOutcome> outcomes =
      options_.use_gyro ? add_odometry(gyro_.finish()) : std::vector<slam::ScanOutcome>{};
  const uint64_t redraws_before = core_.counters().map_redraws;
  std::vector<slam::ScanOutcome> more = core_.finish();
  outcomes.insert(outcomes.end(), more.begin(), more.end());
  std::vector<NodeMessage> out = publish(std::move(outcomes));
  // The final map, unless the last scan's map is it (the final optimisation may redraw it).
  const bool redrawn = core_.counters().map_redraws != redraws_before;
  if (core_.has_map() && last_scan_utime_ && (last_map_utime_ != last_scan_utime_ || redrawn)) {
    out.push_back({options_.channels.map_out, encode_message(to_grid_message(core_.map(), *last_scan_utime_))});
    last_map_utime_ = last_scan_utime_;
  }
  return out;
}

std::vector<NodeMessage> SlamNode::publish(std::vector<slam::ScanOutcome> outcomes) {
  last_outcomes_ = std::move(outcomes);
  std::vector<NodeMessage> out;
  for (const slam::ScanOutcome& o : last_outcomes_) {
    out.push_back({options_.channels.pose_out, encode_message(pose_message(o.utime, o.pose))});
    if (options_.publish_particles && core_.options().mode != slam::SlamMode::kMappingOnly) {
      lcmtypes::particles_t msg;
      msg.utime = o.utime;
      msg.num_particles = static_cast<int32_t>(core_.particles().size());
      msg.particles.reserve(core_.particles().size());
      for (const slam::Particle& p : core_.particles()) {
        lcmtypes::particle_t q;
        q.pose = pose_message(o.utime, p.pose);
        q.parent_pose = pose_message(o.utime, p.parent_pose);
        q.weight = p.weight;
        msg.particles.push_back(q);
      }
      out.push_back({options_.channels.particles_out, encode_message(msg)});
    }
    // Scans without a filter update (no confidence verdict) keep the last message standing.
    if (options_.publish_hypotheses && o.confidence && (!o.hypotheses.empty() || hypotheses_shown_)) {
      lcmtypes::particles_t msg;
      msg.utime = o.utime;
      msg.num_particles = static_cast<int32_t>(o.hypotheses.size());
      for (const slam::PoseHypothesis& h : o.hypotheses) {
        lcmtypes::particle_t q;
        q.pose = pose_message(o.utime, h.pose);
        q.parent_pose = q.pose;
        q.weight = h.weight;
        msg.particles.push_back(q);
      }
      out.push_back({options_.channels.hypotheses_out, encode_message(msg)});
      hypotheses_shown_ = !o.hypotheses.empty();
    }
    if (o.map_due) {
      out.push_back({options_.channels.map_out, encode_message(to_grid_message(core_.map(), o.utime))});
      last_map_utime_ = o.utime;
    }
    last_scan_utime_ = o.utime;
  }
  return out;
}

}  // namespace botlab
