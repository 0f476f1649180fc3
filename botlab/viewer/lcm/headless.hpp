#pragma once
// Rendering a log without a display: one frame as PNG (the state as of a log time), or the
// whole run as a video (OpenCV videoio: .mp4 as MPEG-4 part 2 "mp4v", .avi as Motion JPEG).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "botlab/messages/log_file.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"
#include "botlab/viewer/map_layers.hpp"
#include "botlab/viewer/renderer.hpp"
#include "botlab/viewer/view_transform.hpp"

namespace botlab::viewer {

struct HeadlessOptions {
  cv::Size size{1000, 800};          // frame size [px]
  std::optional<WorldBox> view_box;  // world rectangle to show; default: fit the content
  double min_view_extent_m = 2.0;    // a fitted view shows at least this much on each side
  FeederOptions feeder;
  MapLayerOptions map_layers;
  RenderOptions render;

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct VideoOptions {
  double fps = 10.0;   // video frames per second (of video time)
  double speed = 1.0;  // seconds of log per second of video
  void check() const;  // throws std::invalid_argument: fps in (0, 120], speed in (0, 1000]
};

struct HeadlessReport {
  uint64_t frames = 0;
  double log_duration_s = 0.0;
  double rendered_at_s = 0.0;        // the last frame's log time
  double wall_s = 0.0;               // time spent reading, rendering and writing
  std::vector<std::string> notes;    // of the last frame: missing channels, rejected messages
  std::vector<LogProblem> problems;  // log damage (also summarised in the notes)
};

// The view of a headless frame: the options' view box when given, else a fit of `content` (at
// least min_view_extent_m on a side), inside the HUD's margins (ViewMargins{}).
ViewTransform headless_view(const HeadlessOptions& options, const WorldBox& content);

// The fourcc for a video file name (".mp4" -> mp4v, ".avi" -> MJPG, case-insensitive); throws
// std::invalid_argument naming the extension and the supported ones otherwise.
int video_fourcc(const std::string& path);

// The state as of at_s seconds after the first event (default: the log's end) as a PNG.
// Throws InputError when the log cannot be read or at_s is negative or beyond its end, and
// std::runtime_error when the PNG cannot be written.
HeadlessReport render_log_png(const std::string& log_path, const std::string& png_path, const HeadlessOptions& options,
                              std::optional<double> at_s = std::nullopt);

// Frames at log times 0, speed / fps, 2 speed / fps, ... up to the log's end, in one view that
// fits the whole run. Writes a progress line to `progress` (null: none). Throws like
// render_log_png, and std::invalid_argument for an unknown extension or bad options.
HeadlessReport render_log_video(const std::string& log_path, const std::string& video_path,
                                const HeadlessOptions& options, const VideoOptions& video, std::ostream* progress);

}  // namespace botlab::viewer
