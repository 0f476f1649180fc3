#include "botlab/viewer/lcm/scene_feeder.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "botlab/common/statistics.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

static_assert(botlab::viewer::ExplorationInfo::kStateCompleted ==
                      lcmtypes::exploration_status_t::STATE_COMPLETED_EXPLORATION &&
                  botlab::viewer::ExplorationInfo::kStateFailed ==
                      lcmtypes::exploration_status_t::STATE_FAILED_EXPLORATION,
              "the viewer's exploration state codes are exploration_status_t's");

namespace botlab::viewer {
namespace {

constexpr std::size_t kOffsetWindow = 101;  // messages in the clock-offset median

slam::PoseHistoryOptions history_options() {
  slam::PoseHistoryOptions o;
  o.repair_jumps = false;  // a relocalised SLAM pose is news, not a glitch to hide
  o.keep_s = 5.0;
  return o;
}

void push_offset(std::deque<TimestampUs>& window, TimestampUs offset) {
  window.push_back(offset);
  if (window.size() > kOffsetWindow) window.pop_front();
}

}  // namespace

const std::string& ViewerChannels::of(PoseSource source) const {
  switch (source) {
    case PoseSource::kSlam: return slam_pose;
    case PoseSource::kOdometry: return odometry;
    case PoseSource::kTruth: return true_pose;
  }
  return slam_pose;
}

void FeederOptions::check() const {
  traces.check();
  scan_filter.check();
  if (!std::isfinite(lidar_pose.x) || !std::isfinite(lidar_pose.y) || !std::isfinite(lidar_pose.theta)) {
    throw std::invalid_argument("lidar_pose must be finite");
  }
}

SceneFeeder::SceneFeeder(FeederOptions options)
    : options_(std::move(options)),
      histories_{slam::PoseHistory(history_options()), slam::PoseHistory(history_options()),
                 slam::PoseHistory(history_options())} {
  options_.check();
}

void SceneFeeder::reset() {
  scene_ = Scene{};
  counters_.clear();
  for (slam::PoseHistory& h : histories_) h = slam::PoseHistory(history_options());
  scan_.reset();
  scan_dirty_ = false;
  last_scan_utime_.reset();
  odometry_offsets_us_.clear();
  lidar_offsets_us_.clear();
  scan_problem_.clear();
}

bool SceneFeeder::is_viewer_channel(const std::string& channel) const {
  const ViewerChannels& c = options_.channels;
  return channel == c.map || channel == c.particles || channel == c.slam_pose || channel == c.odometry ||
         channel == c.true_pose || channel == c.path || channel == c.exploration || channel == c.lidar ||
         channel == c.tour || channel == c.hypotheses;
}

void SceneFeeder::observe_time(TimestampUs time_us) {
  if (!scene_.has_events) {
    scene_.start_us = time_us;
    scene_.has_events = true;
  }
  scene_.now_us = std::max(scene_.now_us, time_us);
}

void SceneFeeder::reject(const std::string& channel, std::string why) {
  ChannelCounters& c = counters_[channel];
  ++c.rejected;
  c.last_error = std::move(why);
}

template <class Message>
std::optional<Message> SceneFeeder::decode(const std::string& channel, const std::vector<uint8_t>& data,
                                           const char* type) {
  auto msg = decode_message<Message>(data);
  if (!msg) reject(channel, std::string("does not decode as ") + type);
  return msg;
}

bool SceneFeeder::handle(const std::string& channel, const std::vector<uint8_t>& data, TimestampUs time_us) {
  observe_time(time_us);
  if (!is_viewer_channel(channel)) return false;
  ++counters_[channel].received;
  const ViewerChannels& ch = options_.channels;
  if (channel == ch.map) {
    const auto msg = decode<lcmtypes::occupancy_grid_t>(channel, data, "occupancy_grid_t");
    std::string error;
    auto grid = msg ? grid_from_message(*msg, &error) : std::nullopt;
    if (msg && !grid) reject(channel, error);
    if (grid) {
      scene_.map = std::move(*grid);
      scene_.map_utime = msg->utime;
      ++scene_.map_version;
    }
  } else if (channel == ch.particles) {
    if (const auto msg = decode<lcmtypes::particles_t>(channel, data, "particles_t")) {
      std::vector<Particle> particles;
      particles.reserve(msg->particles.size());
      for (const auto& p : msg->particles) particles.push_back({from_message(p.pose).pose, p.weight});
      scene_.particles = std::move(particles);
      scene_.particles_utime = msg->utime;
    }
  } else if (channel == ch.hypotheses) {
    if (const auto msg = decode<lcmtypes::particles_t>(channel, data, "particles_t")) {
      std::vector<Particle> hypotheses;
      hypotheses.reserve(msg->particles.size());
      for (const auto& p : msg->particles) hypotheses.push_back({from_message(p.pose).pose, p.weight});
      scene_.hypotheses = std::move(hypotheses);
      scene_.hypotheses_utime = msg->utime;
    }
  } else if (channel == ch.path) {
    if (const auto msg = decode<lcmtypes::robot_path_t>(channel, data, "robot_path_t")) {
      std::vector<Pose2> path;
      path.reserve(msg->path.size());
      for (const auto& p : msg->path) path.push_back(from_message(p).pose);
      scene_.path = std::move(path);
      scene_.path_utime = msg->utime;
    }
  } else if (channel == ch.tour) {
    if (const auto msg = decode<lcmtypes::robot_path_t>(channel, data, "robot_path_t")) {
      std::vector<Point2> tour;
      tour.reserve(msg->path.size());
      for (const auto& p : msg->path) tour.push_back({p.x, p.y});
      scene_.tour = std::move(tour);
    }
  } else if (channel == ch.exploration) {
    if (const auto msg = decode<lcmtypes::exploration_status_t>(channel, data, "exploration_status_t")) {
      scene_.exploration = ExplorationInfo{msg->utime, msg->team_number, msg->state, msg->status};
    }
  } else if (channel == ch.lidar) {
    handle_lidar(data, time_us);
  }
  // Pose channels (a channel may feed more than one source if the user names it twice).
  for (std::size_t i = 0; i < kNumPoseSources; ++i) {
    const auto source = static_cast<PoseSource>(i);
    if (channel != ch.of(source)) continue;
    // pose_xyt_t and odometry_t share their fields and fingerprint: one decoder for both.
    const auto msg = decode<lcmtypes::pose_xyt_t>(channel, data, "pose_xyt_t / odometry_t");
    if (!msg) return true;
    const StampedPose2 pose = from_message(*msg);
    if (!scene_.pose(source).add(pose, options_.traces)) {
      reject(channel, "non-finite pose");
      continue;
    }
    histories_[i].add(pose);
    if (source == PoseSource::kOdometry) push_offset(odometry_offsets_us_, time_us - pose.utime);
    if (scan_) scan_dirty_ = true;
  }
  return true;
}

void SceneFeeder::handle_lidar(const std::vector<uint8_t>& data, TimestampUs time_us) {
  const std::string& channel = options_.channels.lidar;
  const auto msg = decode<lcmtypes::lidar_t>(channel, data, "lidar_t");
  if (!msg) return;
  std::string error;
  auto scan = scan_from_message(*msg, options_.lidar_convention, &error);
  if (!scan) {
    reject(channel, error);
    return;
  }
  if (const auto why = slam::scan_problem(*scan)) {
    reject(channel, *why);
    return;
  }
  const TimestampUs period_us = last_scan_utime_ ? scan->utime - *last_scan_utime_ : 0;
  slam::assign_ray_times(*scan, options_.ray_timing, period_us);
  last_scan_utime_ = scan->utime;
  push_offset(lidar_offsets_us_, time_us - scan->utime);
  scan_ = std::move(*scan);
  scan_dirty_ = true;
}

std::optional<TimestampUs> SceneFeeder::robot_clock_offset_us() const {
  if (const auto odometry = median_us({odometry_offsets_us_.begin(), odometry_offsets_us_.end()})) return odometry;
  return median_us({lidar_offsets_us_.begin(), lidar_offsets_us_.end()});
}

void SceneFeeder::project_scan() {
  scan_dirty_ = false;
  std::optional<PoseSource> source;
  switch (options_.scan_pose) {
    case ScanPose::kAuto:
      for (PoseSource s : {PoseSource::kSlam, PoseSource::kTruth, PoseSource::kOdometry}) {
        if (!source && scene_.pose(s).latest) source = s;
      }
      break;
    case ScanPose::kSlam: source = PoseSource::kSlam; break;
    case ScanPose::kOdometry: source = PoseSource::kOdometry; break;
    case ScanPose::kTruth: source = PoseSource::kTruth; break;
  }
  if (!source || !scene_.pose(*source).latest) {
    scene_.scan.reset();
    scan_problem_ = options_.scan_pose == ScanPose::kAuto
                        ? "no pose to place the lidar rays"
                        : "no " + options_.channels.of(*source) + " pose to place the lidar rays";
    return;
  }
  scan_problem_.clear();
  const slam::PoseHistory& history = histories_[static_cast<std::size_t>(*source)];
  const Pose2 newest = scene_.pose(*source).latest->pose;
  TimestampUs shift_us = 0;
  if (*source == PoseSource::kTruth && options_.truth_on_log_clock) shift_us = robot_clock_offset_us().value_or(0);
  const std::function<Pose2(TimestampUs)> pose_at = [&](TimestampUs t) {
    const std::optional<Pose2> p = history.at(t + shift_us);
    return (p ? *p : newest).compose(options_.lidar_pose);
  };
  scene_.scan = SceneScan{scan_->utime, *source, slam::project_scan(*scan_, options_.scan_filter, pose_at).rays};
}

const Scene& SceneFeeder::scene() {
  if (scan_ && scan_dirty_) project_scan();
  return scene_;
}

std::vector<std::string> SceneFeeder::problems() const {
  std::vector<std::string> out;
  for (const auto& [channel, c] : counters_) {
    if (c.rejected == 0) continue;
    out.push_back(channel + ": " + std::to_string(c.rejected) + " of " + std::to_string(c.received) +
                  " messages rejected (" + c.last_error + ")");
  }
  return out;
}

lcmtypes::robot_path_t to_path_message(const std::vector<Pose2>& path, TimestampUs utime) {
  lcmtypes::robot_path_t msg;
  msg.utime = utime;
  for (const Pose2& p : path) msg.path.push_back(to_pose_message({utime, p}));
  msg.path_length = static_cast<int32_t>(msg.path.size());
  return msg;
}

std::vector<std::string> layer_notes(SceneFeeder& feeder, const LayerVisibility& layers,
                                     const std::set<std::string>* channels_in_log) {
  const Scene& scene = feeder.scene();
  const ViewerChannels& ch = feeder.options().channels;
  std::vector<std::string> notes;
  auto need = [&](bool shown, bool has_data, const std::string& channel, const std::string& what) {
    if (!shown || has_data) return;
    if (channels_in_log && !channels_in_log->count(channel)) {
      notes.push_back("no " + channel + " in the log: " + what + " hidden");
    } else {
      notes.push_back("waiting for " + channel + " (" + what + ")");
    }
  };
  need(layers.shown(Layer::kMap) || layers.shown(Layer::kDistances) || layers.shown(Layer::kFrontiers),
       scene.map.has_value(), ch.map, "map, distances, frontiers");
  need(layers.shown(Layer::kParticles), scene.particles.has_value(), ch.particles, "particles");
  need(layers.shown(Layer::kSlamPose), scene.pose(PoseSource::kSlam).latest.has_value(), ch.slam_pose, "SLAM pose");
  need(layers.shown(Layer::kOdometryPose), scene.pose(PoseSource::kOdometry).latest.has_value(), ch.odometry,
       "odometry pose");
  need(layers.shown(Layer::kTruePose), scene.pose(PoseSource::kTruth).latest.has_value(), ch.true_pose, "true pose");
  need(layers.shown(Layer::kPath), scene.path.has_value(), ch.path, "path");
  need(layers.shown(Layer::kExploration), scene.exploration.has_value(), ch.exploration, "exploration state");
  need(layers.shown(Layer::kLidar), scene.scan.has_value() || !feeder.scan_problem().empty(), ch.lidar, "lidar");
  if (layers.shown(Layer::kLidar) && !feeder.scan_problem().empty())
    notes.push_back("lidar hidden: " + feeder.scan_problem());
  for (const std::string& p : feeder.problems()) notes.push_back(p);
  return notes;
}

}  // namespace botlab::viewer
