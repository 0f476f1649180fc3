#include "botlab/viewer/lcm/annotate.hpp"

#include <cstdio>
#include <ctime>

namespace botlab::viewer {
namespace {

std::string seconds(double s, int decimals = 2) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f s", decimals, s);
  return buf;
}

}  // namespace

std::string log_title(const std::string& path, TimestampUs start_us) {
  std::string title = path.substr(path.find_last_of('/') + 1);
  constexpr TimestampUs kYear2001Us = 978307200LL * 1000000LL;
  if (start_us > kYear2001Us) {
    const std::time_t t = static_cast<std::time_t>(start_us / 1000000);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char buf[40];
    std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S UTC", &utc);
    title += std::string("  ") + buf;
  }
  return title;
}

Annotations frame_annotations(const std::string& title, const PlaybackState& playback, SceneFeeder& feeder,
                              const LayerVisibility& layers, const std::set<std::string>* channels_in_log,
                              const std::vector<LogProblem>& log_problems) {
  Annotations a;
  a.title = title;
  const Scene& scene = feeder.scene();
  if (playback.live) {
    a.time_line = scene.has_events ? "live  " + seconds(scene.elapsed_s(), 1) + " since the first message"
                                   : "live  no message yet";
  } else {
    a.time_line = "t " + seconds(playback.position_s) + " of " + seconds(playback.duration_s);
    if (playback.show_speed) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "  speed x%g", playback.speed);
      a.time_line += buf;
      if (playback.paused) a.time_line += "  PAUSED";
    }
    a.slider = playback.duration_s > 0.0 ? playback.position_s / playback.duration_s : 1.0;
    a.slider_start = "0 s";
    a.slider_end = seconds(playback.duration_s, 1);
  }
  a.notes = layer_notes(feeder, layers, channels_in_log);
  if (!log_problems.empty()) {
    a.notes.push_back("log damaged: " + std::to_string(log_problems.size()) +
                      (log_problems.size() == 1 ? " problem" : " problems") + ", first " +
                      describe(log_problems.front()));
  }
  return a;
}

}  // namespace botlab::viewer
