#pragma once
// The text a frame carries: title, time line, notes (missing channels, rejected messages, log
// damage) and the time slider, the same for the window, PNG and video.
#include <set>
#include <string>
#include <vector>

#include "botlab/messages/log_file.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"
#include "botlab/viewer/renderer.hpp"

namespace botlab::viewer {

struct PlaybackState {
  bool live = false;        // live LCM: no slider, no log end
  double position_s = 0.0;  // log time shown
  double duration_s = 0.0;  // the log's span
  double speed = 1.0;       // playback speed factor (window mode)
  bool paused = false;
  bool show_speed = false;  // window mode: say speed and pause state
};

// "NAME.log  2017-12-08 18:39:13 UTC" (the date of the first event, when it is a plausible
// wall-clock time, i.e. after 2001; simulator logs start near 0 and get none).
std::string log_title(const std::string& path, TimestampUs start_us);

// Title, time line, slider and notes for a frame. `channels_in_log` (null when live) turns
// "waiting for X" into "no X in the log". Log problems are summarised in one note.
Annotations frame_annotations(const std::string& title, const PlaybackState& playback, SceneFeeder& feeder,
                              const LayerVisibility& layers, const std::set<std::string>* channels_in_log,
                              const std::vector<LogProblem>& log_problems);

}  // namespace botlab::viewer
