#pragma once
// Logs for the viewer: a first pass that learns what a log holds (its span, channels, damage
// and the world extent of everything drawn), and a player that gives the scene as of any time
// of a log held in memory (window mode: seek back and forth). Logs are read through
// botlab::LogReader, so damaged logs are handled exactly as by botlab-log: a damaged event is
// reported with its byte offset and reading resynchronises on the next one; a truncated last
// event is reported; everything readable is shown.
//
// Time is "log time": seconds after the log's first event, by event timestamps. Events are
// applied in file order; the state at time t holds every event before the first one stamped
// later than t.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"
#include "botlab/viewer/scene.hpp"

namespace botlab::viewer {

struct LogOverview {
  std::string path;
  uint64_t events = 0;
  TimestampUs start_us = 0;
  TimestampUs end_us = 0;
  std::map<std::string, uint64_t> channel_events;
  std::vector<LogProblem> problems;
  // Everything the viewer draws over the whole log: every map's known cells, every pose, path
  // and particle (for a whole-run view, e.g. a video's).
  WorldBox content;

  double duration_s() const { return us_to_seconds(end_us - start_us); }
  std::set<std::string> channels() const;
};

// Reads the whole log once. Throws InputError when it cannot be opened or holds no event.
LogOverview survey_log(const std::string& path, const FeederOptions& feeder_options);

// "corrupt at byte N: ... (skipped M bytes)" lines, one per problem.
std::vector<std::string> describe_problems(const std::vector<LogProblem>& problems);

class LogPlayer {
 public:
  // Reads every event of the log into memory. Throws InputError when it cannot be opened or
  // holds no event.
  LogPlayer(const std::string& path, FeederOptions feeder_options);

  double duration_s() const { return us_to_seconds(events_.back().timestamp_us - events_.front().timestamp_us); }
  double position_s() const { return position_s_; }
  // The scene becomes the state as of t_s (clamped to [0, duration]). Forward: the events in
  // between are applied. Backward: the scene is rebuilt from the start, decoding only what the
  // state needs (every pose, for the traces; the last map, particles, path, status and two scans).
  void seek(double t_s);

  SceneFeeder& feeder() { return feeder_; }
  const std::vector<LogProblem>& problems() const { return problems_; }
  const std::set<std::string>& channels() const { return channels_; }
  const std::string& path() const { return path_; }

 private:
  std::size_t end_index(double t_s) const;  // first event stamped later than t_s

  std::string path_;
  std::vector<LogEvent> events_;
  std::vector<LogProblem> problems_;
  std::set<std::string> channels_;
  SceneFeeder feeder_;
  std::size_t next_ = 0;  // events [0, next_) are in the scene
  double position_s_ = 0.0;
};

}  // namespace botlab::viewer
