#include "botlab/viewer/lcm/log_playback.hpp"

#include <algorithm>
#include <cmath>

#include "botlab/common/input_error.hpp"

namespace botlab::viewer {

std::set<std::string> LogOverview::channels() const {
  std::set<std::string> out;
  for (const auto& [channel, n] : channel_events) out.insert(channel);
  return out;
}

LogOverview survey_log(const std::string& path, const FeederOptions& feeder_options) {
  LogReader reader(path);
  LogOverview overview;
  overview.path = path;
  SceneFeeder feeder(feeder_options);
  uint64_t map_version = 0;
  while (auto event = reader.next()) {
    if (overview.events == 0) overview.start_us = event->timestamp_us;
    overview.end_us = std::max(overview.end_us, event->timestamp_us);
    ++overview.events;
    ++overview.channel_events[event->channel];
    if (!feeder.handle(event->channel, event->data, event->timestamp_us)) continue;
    const Scene& scene = feeder.scene();
    if (scene.map && scene.map_version != map_version) {
      map_version = scene.map_version;
      overview.content.add(known_cells_box(*scene.map));
    }
    if (event->channel == feeder_options.channels.path && scene.path) {
      for (const Pose2& p : *scene.path) overview.content.add(Point2{p.x, p.y});
    }
    if (event->channel == feeder_options.channels.particles && scene.particles) {
      for (const Particle& p : *scene.particles) overview.content.add(Point2{p.pose.x, p.pose.y});
    }
  }
  overview.problems = reader.problems();
  if (overview.events == 0) throw InputError(path, 0, "no readable event in the log");
  overview.content.add(content_box(feeder.scene()));
  return overview;
}

std::vector<std::string> describe_problems(const std::vector<LogProblem>& problems) {
  std::vector<std::string> out;
  out.reserve(problems.size());
  for (const LogProblem& p : problems) out.push_back(describe(p));
  return out;
}

LogPlayer::LogPlayer(const std::string& path, FeederOptions feeder_options)
    : path_(path), feeder_(std::move(feeder_options)) {
  LogReader reader(path);
  while (auto event = reader.next()) {
    channels_.insert(event->channel);
    events_.push_back(std::move(*event));
  }
  problems_ = reader.problems();
  if (events_.empty()) throw InputError(path, 0, "no readable event in the log");
  feeder_.observe_time(events_.front().timestamp_us);
}

std::size_t LogPlayer::end_index(double t_s) const {
  const TimestampUs limit = events_.front().timestamp_us + seconds_to_us(t_s);
  std::size_t i = 0;
  while (i < events_.size() && events_[i].timestamp_us <= limit) ++i;
  return i;
}

void LogPlayer::seek(double t_s) {
  if (!std::isfinite(t_s)) return;
  t_s = std::clamp(t_s, 0.0, duration_s());
  const std::size_t end = end_index(t_s);
  if (end >= next_) {
    for (std::size_t i = next_; i < end; ++i)
      feeder_.handle(events_[i].channel, events_[i].data, events_[i].timestamp_us);
  } else {
    // Rebuild: only the last message of each latest-state channel matters (two for the lidar,
    // whose ray timing may use the period between scans); poses are all needed for the traces.
    const ViewerChannels& ch = feeder_.options().channels;
    std::map<std::string, int> wanted = {{ch.map, 1},  {ch.particles, 1},   {ch.hypotheses, 1},
                                         {ch.path, 1}, {ch.exploration, 1}, {ch.lidar, 2}};
    for (PoseSource s : {PoseSource::kSlam, PoseSource::kOdometry, PoseSource::kTruth}) wanted.erase(ch.of(s));
    std::vector<bool> keep(end, false);
    for (std::size_t i = end; i-- > 0;) {
      auto it = wanted.find(events_[i].channel);
      if (it == wanted.end()) {
        keep[i] = feeder_.is_viewer_channel(events_[i].channel);  // a pose channel
      } else if (it->second > 0) {
        keep[i] = true;
        --it->second;
      }
    }
    feeder_.reset();
    feeder_.observe_time(events_.front().timestamp_us);
    for (std::size_t i = 0; i < end; ++i) {
      if (keep[i]) feeder_.handle(events_[i].channel, events_[i].data, events_[i].timestamp_us);
    }
    if (end > 0) feeder_.observe_time(events_[end - 1].timestamp_us);
  }
  next_ = end;
  position_s_ = t_s;
}

}  // namespace botlab::viewer
