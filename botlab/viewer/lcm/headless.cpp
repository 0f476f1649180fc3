#include "botlab/viewer/lcm/headless.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <opencv2/videoio.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/viewer/lcm/annotate.hpp"
#include "botlab/viewer/lcm/log_playback.hpp"

namespace botlab::viewer {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Reads events into the feeder up to `limit_us` (inclusive); the event that passed it is kept
// in `pending` for the next call.
void feed_until(LogReader& reader, std::optional<LogEvent>& pending, SceneFeeder& feeder, TimestampUs limit_us) {
  for (;;) {
    if (!pending) pending = reader.next();
    if (!pending || pending->timestamp_us > limit_us) return;
    feeder.handle(pending->channel, pending->data, pending->timestamp_us);
    pending.reset();
  }
}

}  // namespace

ViewTransform headless_view(const HeadlessOptions& o, const WorldBox& content) {
  return ViewTransform::fit(o.view_box.value_or(content), o.size, {}, o.view_box ? 1e-3 : o.min_view_extent_m);
}

void HeadlessOptions::check() const {
  if (size.width < 64 || size.height < 64 || size.width > 8192 || size.height > 8192) {
    throw std::invalid_argument("frame size must be 64..8192 pixels on each side");
  }
  if (view_box && (view_box->empty || !(view_box->width() > 0) || !(view_box->height() > 0))) {
    throw std::invalid_argument("view box must have x0 < x1 and y0 < y1");
  }
  if (!(min_view_extent_m > 0.0)) throw std::invalid_argument("min_view_extent_m must be positive");
  feeder.check();
  map_layers.check();
  render.check();
}

void VideoOptions::check() const {
  if (!(fps > 0.0 && fps <= 120.0)) throw std::invalid_argument("--fps must be in (0, 120]");
  if (!(speed > 0.0 && speed <= 1000.0)) throw std::invalid_argument("--speed must be in (0, 1000]");
}

int video_fourcc(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".mp4") return cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  if (ext == ".avi") return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  throw std::invalid_argument(path + ": unknown video extension '" + ext + "' (use .mp4 or .avi)");
}

HeadlessReport render_log_png(const std::string& log_path, const std::string& png_path, const HeadlessOptions& options,
                              std::optional<double> at_s) {
  options.check();
  const auto t0 = Clock::now();
  const LogOverview overview = survey_log(log_path, options.feeder);
  const double duration = overview.duration_s();
  if (at_s && (!std::isfinite(*at_s) || *at_s < 0.0)) throw InputError(log_path, 0, "--at must be >= 0 seconds");
  if (at_s && *at_s > duration + 1e-6) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "--at %.3f s is beyond the end of the log (its last event is %.3f s after the first)", *at_s,
                  duration);
    throw InputError(log_path, 0, buf);
  }
  const double t = at_s.value_or(duration);

  LogReader reader(log_path);
  SceneFeeder feeder(options.feeder);
  std::optional<LogEvent> pending;
  feed_until(reader, pending, feeder, overview.start_us + seconds_to_us(t));
  MapLayers layers(options.map_layers);
  const Scene& scene = feeder.scene();
  layers.update(scene);
  Renderer renderer(options.render);
  const std::set<std::string> channels = overview.channels();
  PlaybackState playback;
  playback.position_s = t;
  playback.duration_s = duration;
  const Annotations a = frame_annotations(log_title(log_path, overview.start_us), playback, feeder,
                                          options.render.layers, &channels, overview.problems);
  write_png(renderer.render(scene, layers, headless_view(options, content_box(scene)), a), png_path);

  HeadlessReport report;
  report.frames = 1;
  report.log_duration_s = duration;
  report.rendered_at_s = t;
  report.notes = a.notes;
  report.problems = overview.problems;
  report.wall_s = since(t0);
  return report;
}

HeadlessReport render_log_video(const std::string& log_path, const std::string& video_path,
                                const HeadlessOptions& options, const VideoOptions& video, std::ostream* progress) {
  options.check();
  video.check();
  const int fourcc = video_fourcc(video_path);
  const auto t0 = Clock::now();
  const LogOverview overview = survey_log(log_path, options.feeder);
  const double duration = overview.duration_s();
  const double step_s = video.speed / video.fps;
  const auto frames = static_cast<uint64_t>(std::floor(duration / step_s + 1e-9)) + 1;

  cv::VideoWriter writer(video_path, fourcc, video.fps, options.size, true);
  if (!writer.isOpened()) {
    throw std::runtime_error(video_path + ": cannot open a video writer (" +
                             (fourcc == cv::VideoWriter::fourcc('m', 'p', '4', 'v') ? "mp4v" : "MJPG") +
                             " codec; try the other of .mp4 / .avi)");
  }
  LogReader reader(log_path);
  SceneFeeder feeder(options.feeder);
  std::optional<LogEvent> pending;
  MapLayers layers(options.map_layers);
  Renderer renderer(options.render);
  const ViewTransform view = headless_view(options, overview.content);
  const std::set<std::string> channels = overview.channels();
  const std::string title = log_title(log_path, overview.start_us);
  PlaybackState playback;
  playback.duration_s = duration;
  HeadlessReport report;
  auto last_print = Clock::now() - std::chrono::seconds(1);
  for (uint64_t k = 0; k < frames; ++k) {
    const double t = std::min(duration, static_cast<double>(k) * step_s);
    feed_until(reader, pending, feeder, overview.start_us + seconds_to_us(t));
    const Scene& scene = feeder.scene();
    layers.update(scene);
    playback.position_s = t;
    const Annotations a =
        frame_annotations(title, playback, feeder, options.render.layers, &channels, overview.problems);
    writer.write(renderer.render(scene, layers, view, a));
    report.notes = a.notes;
    report.rendered_at_s = t;
    if (progress && (since(last_print) >= 0.25 || k + 1 == frames)) {
      last_print = Clock::now();
      char buf[128];
      std::snprintf(buf, sizeof(buf), "\rbotgui: frame %llu/%llu  log %.1f/%.1f s  %3.0f%%",
                    static_cast<unsigned long long>(k + 1), static_cast<unsigned long long>(frames), t, duration,
                    100.0 * static_cast<double>(k + 1) / static_cast<double>(frames));
      *progress << buf << std::flush;
    }
  }
  if (progress) *progress << "\n";
  writer.release();
  report.frames = frames;
  report.log_duration_s = duration;
  report.problems = overview.problems;
  report.wall_s = since(t0);
  return report;
}

}  // namespace botlab::viewer
