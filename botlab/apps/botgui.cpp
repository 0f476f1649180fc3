// botgui: BotLab's viewer. Draws the occupancy map, obstacle distances, frontiers, particles,
// the SLAM / odometry / true poses with their traces, the planned path, the exploration state
// and the lidar rays, live from LCM or from a log (with a time slider), in a window or headless
// (one PNG frame, or a video of the whole run). In a window, a click on the map plans an A* path
// from the robot to it on the current map and (live) publishes it on CONTROLLER_PATH.
//
// The work is in botlab/viewer (scene, view, renderer: no LCM) and botlab/viewer/lcm (messages
// -> scene, log playback, headless rendering); this file is the command line and the window.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <deque>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/highgui.hpp>

#include "botlab/common/robot_model.hpp"
#include "botlab/common/grid_image.hpp"
#include "botlab/viewer/display_check.hpp"
#include "botlab/viewer/lcm/annotate.hpp"
#include "botlab/viewer/lcm/goal_sender.hpp"
#include "botlab/viewer/lcm/headless.hpp"
#include "botlab/viewer/lcm/log_playback.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"

namespace {

using namespace botlab;
using namespace botlab::viewer;
using Clock = std::chrono::steady_clock;

constexpr int kExitUsage = 2;
constexpr int kExitError = 1;
constexpr char kWindow[] = "botgui";

struct Options {
  std::string lcm_url;
  std::string log_path;
  std::string png_path;
  std::string video_path;
  std::optional<double> at_s;
  VideoOptions video;
  std::string size = "1000x800";
  std::vector<double> view;
  std::string show, hide;
  std::string lidar_convention = "clockwise";
  std::string ray_timing = "logged";
  double ray_time_offset_s = 0.0;
  std::string scan_pose = "auto";
  double robot_radius_m = kMbotClassic.planning_radius_m();  // as the explorer plans
  double quit_after_s = 0.0;
  bool paused = false;
  bool quiet = false;
  std::string save_on_quit;
  HeadlessOptions headless;
};

cv::Size parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> extra)) {
    throw std::invalid_argument("--size '" + s + "': expected WIDTHxHEIGHT, e.g. 1000x800");
  }
  return {w, h};
}

// Fills the library options from the command line; throws std::invalid_argument for usage errors.
void resolve(Options& o) {
  if (o.lcm_url.empty() == o.log_path.empty()) throw std::invalid_argument("give exactly one of --lcm-url and --log");
  const bool headless = !o.png_path.empty() || !o.video_path.empty();
  if (headless && o.log_path.empty()) {
    throw std::invalid_argument("--png and --video render a log: use them with --log (live input has no end)");
  }
  if (!o.png_path.empty() && !o.video_path.empty()) throw std::invalid_argument("give one of --png and --video");
  if (!o.video_path.empty()) {
    video_fourcc(o.video_path);  // unknown extension: std::invalid_argument
    if (o.at_s) throw std::invalid_argument("--at selects one frame: use it with --png (or in the window)");
  }
  HeadlessOptions& h = o.headless;
  h.size = parse_size(o.size);
  if (!o.view.empty()) {
    if (o.view.size() != 4 || !(o.view[0] < o.view[2]) || !(o.view[1] < o.view[3])) {
      throw std::invalid_argument("--view: expected x0,y0,x1,y1 [m] with x0 < x1 and y0 < y1");
    }
    WorldBox box;
    box.add(Point2{o.view[0], o.view[1]});
    box.add(Point2{o.view[2], o.view[3]});
    h.view_box = box;
  }
  h.render.layers.apply(o.show, o.hide);
  h.feeder.lidar_convention =
      o.lidar_convention == "clockwise" ? slam::AngleConvention::kClockwise : slam::AngleConvention::kCounterClockwise;
  h.feeder.ray_timing.mode = o.ray_timing == "spread" ? slam::RayTimingOptions::Mode::kSpreadOverPeriod
                                                      : slam::RayTimingOptions::Mode::kLogged;
  h.feeder.ray_timing.time_offset_us = seconds_to_us(o.ray_time_offset_s);
  h.feeder.scan_pose = o.scan_pose == "slam"       ? ScanPose::kSlam
                       : o.scan_pose == "odometry" ? ScanPose::kOdometry
                       : o.scan_pose == "truth"    ? ScanPose::kTruth
                                                   : ScanPose::kAuto;
  if (!(o.robot_radius_m >= 0.0)) throw std::invalid_argument("--robot-radius must be >= 0");
  if (!(o.quit_after_s >= 0.0)) throw std::invalid_argument("--quit-after must be >= 0");
  h.check();
  o.video.check();
}

void print_notes(const std::vector<std::string>& notes, const std::vector<LogProblem>& problems) {
  for (const LogProblem& p : problems) std::cerr << "warning: " << describe(p) << "\n";
  for (const std::string& n : notes) {
    if (n.rfind("log damaged", 0) == 0) continue;  // said above, problem by problem
    std::cerr << "botgui: note: " << n << "\n";
  }
}

int run_headless(const Options& o) {
  if (!o.png_path.empty()) {
    const HeadlessReport r = render_log_png(o.log_path, o.png_path, o.headless, o.at_s);
    print_notes(r.notes, r.problems);
    if (!o.quiet) {
      std::printf("botgui: %s at %.2f s of %.2f s -> %s (%dx%d) in %.2f s\n", o.log_path.c_str(), r.rendered_at_s,
                  r.log_duration_s, o.png_path.c_str(), o.headless.size.width, o.headless.size.height, r.wall_s);
    }
    return 0;
  }
  const HeadlessReport r =
      render_log_video(o.log_path, o.video_path, o.headless, o.video, o.quiet ? nullptr : &std::cerr);
  print_notes(r.notes, r.problems);
  if (!o.quiet) {
    std::printf("botgui: %s -> %s: %llu frames (%dx%d, %g fps, speed x%g, %.2f s of log) in %.2f s (%.1f frames/s)\n",
                o.log_path.c_str(), o.video_path.c_str(), static_cast<unsigned long long>(r.frames),
                o.headless.size.width, o.headless.size.height, o.video.fps, o.video.speed, r.log_duration_s, r.wall_s,
                r.wall_s > 0 ? static_cast<double>(r.frames) / r.wall_s : 0.0);
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Window mode.

struct MouseEvent {
  int event, x, y, flags;
};

void on_mouse(int event, int x, int y, int flags, void* queue) {
  static_cast<std::deque<MouseEvent>*>(queue)->push_back({event, x, y, flags});
}

// Live LCM input: every message goes to the scene feeder, stamped with its receive time.
struct LiveInput {
  SceneFeeder* feeder = nullptr;
  uint64_t messages = 0;
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const auto* bytes = static_cast<const uint8_t*>(rbuf->data);
    feeder->handle(channel, std::vector<uint8_t>(bytes, bytes + rbuf->data_size), rbuf->recv_utime);
    ++messages;
  }
};

enum class Key { kNone, kLeft, kRight, kUp, kDown, kChar };

// waitKeyEx codes differ by backend: Qt gives Qt::Key values for arrows (0x01000012..15),
// GTK gives X keysyms (0xff51..54) with modifier bits above 16.
std::pair<Key, int> decode_key(int code) {
  if (code < 0) return {Key::kNone, 0};
  switch (code) {
    case 0x01000012: return {Key::kLeft, 0};
    case 0x01000013: return {Key::kUp, 0};
    case 0x01000014: return {Key::kRight, 0};
    case 0x01000015: return {Key::kDown, 0};
    default: break;
  }
  const int k = code & 0xFFFF;
  switch (k) {
    case 0xff51: return {Key::kLeft, 0};
    case 0xff52: return {Key::kUp, 0};
    case 0xff53: return {Key::kRight, 0};
    case 0xff54: return {Key::kDown, 0};
    default: break;
  }
  if (k < 256) return {Key::kChar, k};
  return {Key::kNone, 0};
}

std::vector<std::pair<std::string, std::string>> help_lines(const LayerVisibility& layers, bool live) {
  std::vector<std::pair<std::string, std::string>> lines = {
      {"h  ?", "show / hide this help"},
      {"q  Esc", "quit"},
      {"click", live ? "goal: A* path from the robot, published on CONTROLLER_PATH"
                     : "goal: A* path from the robot (log: shown, not sent)"},
      {"drag", "pan (left button on the map, or right button)"},
      {"wheel  +  -", "zoom (with Qt windows the wheel magnifies the picture)"},
      {"arrows", "pan"},
      {"0", "back to the fitted view (or --view), refitting as the map grows"},
      {"r", "follow the robot"},
      {"x", "clear the goal"},
      {"s", "save this frame as botgui-N.png"},
  };
  if (!live) {
    lines.push_back({"space", "pause / play"});
    lines.push_back({"[  ]", "half / double speed"});
    lines.push_back({",  .", "back / forward 1 s"});
    lines.push_back({"<  >", "back / forward 10 s"});
    lines.push_back({"slider", "click or drag to seek"});
  }
  for (const LayerInfo& info : layer_table()) {
    lines.push_back({std::string(1, info.key), std::string(info.name) + ": " + info.description +
                                                   (layers.shown(info.layer) ? "  [on]" : "  [off]")});
  }
  return lines;
}

class WindowApp {
 public:
  explicit WindowApp(const Options& o)
      : o_(o),
        view_(headless_view(o.headless, {})),
        layers_(o.headless.map_layers),
        renderer_(o.headless.render),
        planner_([&] {
          planning::AstarOptions a;
          a.robot_radius_m = o.robot_radius_m;
          return a;
        }()) {}

  int run() {
    open_input();
    open_window();
    const auto started = Clock::now();
    auto last_tick = started;
    uint64_t frames = 0;
    while (!quit_) {
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last_tick).count();
      last_tick = now;
      advance_input(dt);
      handle_mouse(*feeder_, player_.get(), lcm_.get(), qt_);
      show_frame();
      ++frames;
      const int code = cv::waitKeyEx(15);
      handle_key(code, player_.get());
      if (o_.quit_after_s > 0 && std::chrono::duration<double>(Clock::now() - started).count() >= o_.quit_after_s) {
        quit_ = true;
      }
      if (frames > 2 && cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) < 1.0) quit_ = true;  // closed
    }
    if (!o_.save_on_quit.empty()) {
      write_png(renderer_.render(feeder_->scene(), layers_, view_, annotations(playback_position())), o_.save_on_quit);
    }
    cv::destroyAllWindows();
    if (!o_.quiet) {
      const double wall = std::chrono::duration<double>(Clock::now() - started).count();
      std::printf("botgui: %llu frames in %.1f s (%.1f frames/s)%s\n", static_cast<unsigned long long>(frames), wall,
                  wall > 0 ? static_cast<double>(frames) / wall : 0.0,
                  live_ ? (", " + std::to_string(live_input_.messages) + " LCM messages").c_str() : "");
    }
    return 0;
  }

 private:
  // The log, played from --at, or the live LCM, every message to the scene feeder.
  void open_input() {
    if (!o_.log_path.empty()) {
      player_ = std::make_unique<LogPlayer>(o_.log_path, o_.headless.feeder);
      for (const LogProblem& p : player_->problems()) std::cerr << "warning: " << describe(p) << "\n";
      if (o_.at_s && *o_.at_s > player_->duration_s() + 1e-6) {
        throw std::invalid_argument("--at " + std::to_string(*o_.at_s) + " s is beyond the end of the log (" +
                                    std::to_string(player_->duration_s()) + " s)");
      }
      player_->seek(o_.at_s.value_or(0.0));
      feeder_ = &player_->feeder();
      title_ = log_title(o_.log_path, feeder_->scene().start_us);
      paused_ = o_.paused;
      speed_ = o_.video.speed;
    } else {
      lcm_ = std::make_unique<lcm::LCM>(o_.lcm_url);
      if (!lcm_->good()) throw std::runtime_error("cannot open LCM at '" + o_.lcm_url + "'");
      live_feeder_ = std::make_unique<SceneFeeder>(o_.headless.feeder);
      feeder_ = live_feeder_.get();
      live_input_.feeder = feeder_;
      lcm_->subscribe(".*", &LiveInput::on_message, &live_input_);
      title_ = "LCM " + o_.lcm_url;
    }
    live_ = !player_;
    lcm_open_ = live_;
    auto_fit_ = !o_.headless.view_box;  // --view: that rectangle, as the user asked
  }

  void open_window() {
    cv::namedWindow(kWindow, cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
    cv::resizeWindow(kWindow, o_.headless.size.width, o_.headless.size.height);
    cv::setMouseCallback(kWindow, on_mouse, &mouse_);
    qt_ = true;
    try {
      cv::displayStatusBar(kWindow, "", 1);
    } catch (const cv::Exception&) {
      qt_ = false;
    }
    if (!o_.quiet) std::printf("botgui: %s; press h in the window for help\n", title_.c_str());
  }

  // Live: what has arrived, for at most 30 ms. Log: dt [s] of wall time at the playing speed.
  void advance_input(double dt) {
    if (live_ && lcm_open_) {
      const auto until = Clock::now() + std::chrono::milliseconds(30);
      while (Clock::now() < until) {
        const int r = lcm_->handleTimeout(0);
        if (r < 0) {
          lcm_open_ = false;
          set_status("LCM input ended (or failed): showing what arrived");
        }
        if (r <= 0) break;
      }
    } else if (player_ && !paused_) {
      player_->seek(player_->position_s() + dt * speed_);
      if (player_->position_s() >= player_->duration_s()) paused_ = true;
    }
  }

  // The scene in the view (refitted or following the robot as asked), drawn and shown.
  void show_frame() {
    const Scene& scene = feeder_->scene();
    layers_.update(scene);
    if (auto_fit_) view_ = headless_view(o_.headless, content_box(scene));
    if (follow_) {
      if (const auto pose = scene.best_pose()) view_.center_on({pose->pose.x, pose->pose.y});
    }
    PlaybackState playback = playback_position();
    playback.show_speed = true;
    playback.paused = paused_;
    playback.speed = speed_;
    Annotations a = annotations(playback);
    if (Clock::now() < status_until_) a.status = status_;
    a.cursor = cursor_;
    a.help = help_;
    if (help_) a.help_lines = help_lines(renderer_.options().layers, live_);
    const cv::Mat& frame = renderer_.render(scene, layers_, view_, a);
    cv::imshow(kWindow, frame);
    shown_ = &frame;
  }

  PlaybackState playback_position() const {
    PlaybackState playback;
    playback.live = live_;
    if (player_) {
      playback.position_s = player_->position_s();
      playback.duration_s = player_->duration_s();
    }
    return playback;
  }

  // The frame's annotations with the goal and its path.
  Annotations annotations(const PlaybackState& playback) {
    Annotations a = frame_annotations(title_, playback, *feeder_, renderer_.options().layers,
                                      player_ ? &player_->channels() : nullptr,
                                      player_ ? player_->problems() : std::vector<LogProblem>{});
    a.goal = goal_;
    a.goal_path = goal_path_;
    return a;
  }

  void set_status(const std::string& s) {
    status_ = s;
    status_until_ = Clock::now() + std::chrono::seconds(8);
    if (!o_.quiet) std::printf("botgui: %s\n", s.c_str());
  }

  void send_goal(Point2 goal, SceneFeeder& feeder, lcm::LCM* lcm) {
    const TimestampUs now_us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    GoalPublisher publish;
    if (lcm) {
      publish = [lcm](const NodeMessage& m) {
        return lcm->publish(m.channel, m.data.data(), static_cast<unsigned int>(m.data.size())) == 0;
      };
    }
    const GoalOutcome outcome =
        viewer::send_goal(feeder.scene(), layers_, planner_, goal, publish, feeder.options().channels.path, now_us);
    goal_ = goal;
    goal_path_ = outcome.path;
    set_status(outcome.status);
  }

  void handle_mouse(SceneFeeder& feeder, LogPlayer* player, lcm::LCM* lcm, bool qt) {
    const SliderLayout slider = slider_layout(view_.image_size());
    while (!mouse_.empty()) {
      const MouseEvent e = mouse_.front();
      mouse_.pop_front();
      const cv::Point p(e.x, e.y);
      switch (e.event) {
        case cv::EVENT_LBUTTONDOWN:
        case cv::EVENT_RBUTTONDOWN:
        case cv::EVENT_MBUTTONDOWN:
          press_ = p;
          last_drag_ = p;
          dragged_ = false;
          on_slider_ = player && e.event == cv::EVENT_LBUTTONDOWN && slider.hit_area.contains(p);
          if (on_slider_) player->seek(slider.fraction_at(e.x) * player->duration_s());
          break;
        case cv::EVENT_MOUSEMOVE:
          cursor_ = view_.to_world({e.x + 0.5, e.y + 0.5});
          if (on_slider_ && (e.flags & cv::EVENT_FLAG_LBUTTON)) {
            player->seek(slider.fraction_at(e.x) * player->duration_s());
          } else if (press_ && (e.flags & (cv::EVENT_FLAG_LBUTTON | cv::EVENT_FLAG_RBUTTON | cv::EVENT_FLAG_MBUTTON))) {
            if (std::hypot(e.x - press_->x, e.y - press_->y) > 4) dragged_ = true;
            if (dragged_) {
              view_.pan_pixels(e.x - last_drag_.x, e.y - last_drag_.y);
              auto_fit_ = false;
              follow_ = false;
            }
            last_drag_ = p;
          }
          break;
        case cv::EVENT_LBUTTONUP:
          if (press_ && !dragged_ && !on_slider_) send_goal(view_.to_world({e.x + 0.5, e.y + 0.5}), feeder, lcm);
          press_.reset();
          on_slider_ = false;
          break;
        case cv::EVENT_RBUTTONUP:
        case cv::EVENT_MBUTTONUP: press_.reset(); break;
        case cv::EVENT_MOUSEWHEEL:
          if (!qt) {
            view_.zoom_at({e.x + 0.5, e.y + 0.5}, cv::getMouseWheelDelta(e.flags) > 0 ? 1.25 : 0.8);
            auto_fit_ = false;
          }
          break;
        default: break;
      }
    }
  }

  void handle_key(int code, LogPlayer* player) {
    const auto [key, c] = decode_key(code);
    const cv::Point2d centre(0.5 * view_.image_size().width, 0.5 * view_.image_size().height);
    auto pan = [&](double dx, double dy) {
      view_.pan_pixels(dx, dy);
      auto_fit_ = false;
      follow_ = false;
    };
    switch (key) {
      case Key::kNone: return;
      case Key::kLeft: return pan(80, 0);
      case Key::kRight: return pan(-80, 0);
      case Key::kUp: return pan(0, 80);
      case Key::kDown: return pan(0, -80);
      case Key::kChar: break;
    }
    auto seek_by = [&](double ds) {
      if (player) player->seek(player->position_s() + ds);
    };
    switch (c) {
      case 'q':
      case 27: quit_ = true; return;
      case 'h':
      case '?': help_ = !help_; return;
      case ' ':
        if (player) {
          if (paused_ && player->position_s() >= player->duration_s()) player->seek(0.0);  // replay from the start
          paused_ = !paused_;
        }
        return;
      case '[': speed_ = std::max(1.0 / 64, speed_ / 2); return;
      case ']': speed_ = std::min(64.0, speed_ * 2); return;
      case ',': return seek_by(-1.0);
      case '.': return seek_by(1.0);
      case '<': return seek_by(-10.0);
      case '>': return seek_by(10.0);
      case '+':
      case '=':
        view_.zoom_at(centre, 1.25);
        auto_fit_ = false;
        return;
      case '-':
      case '_':
        view_.zoom_at(centre, 0.8);
        auto_fit_ = false;
        return;
      case '0':
        auto_fit_ = true;
        follow_ = false;
        return;  // back to the fit (or --view)
      case 'r':
        follow_ = !follow_;
        if (follow_) auto_fit_ = false;
        return;
      case 'x':
        goal_.reset();
        goal_path_.clear();
        return;
      case 's': {
        const std::string name = "botgui-" + std::to_string(++screenshots_) + ".png";
        if (shown_) write_png(*shown_, name);
        set_status("saved " + name);
        return;
      }
      default: break;
    }
    renderer_.options().layers.toggle_key(c);  // a layer key (or nothing)
  }

  const Options& o_;
  // The input: live LCM (lcm_, live_input_, live_feeder_) or a log (player_); feeder_ is its scene.
  std::unique_ptr<lcm::LCM> lcm_;
  LiveInput live_input_;
  std::unique_ptr<LogPlayer> player_;
  SceneFeeder* feeder_ = nullptr;
  std::unique_ptr<SceneFeeder> live_feeder_;
  bool live_ = false;
  bool lcm_open_ = false;
  bool qt_ = true;  // Qt's window magnifies on the wheel itself; only other backends need ours
  ViewTransform view_;
  MapLayers layers_;
  Renderer renderer_;
  planning::AstarPlanner planner_;
  std::deque<MouseEvent> mouse_;
  std::string title_;
  std::optional<cv::Point> press_;
  cv::Point last_drag_;
  bool dragged_ = false;
  bool on_slider_ = false;
  std::optional<Point2> cursor_;
  std::optional<Point2> goal_;
  std::vector<Pose2> goal_path_;
  std::string status_;
  Clock::time_point status_until_{};
  bool auto_fit_ = true;  // refit to the content every frame until the user pans or zooms
  bool follow_ = false;
  bool help_ = false;
  bool paused_ = false;
  bool quit_ = false;
  double speed_ = 1.0;
  int screenshots_ = 0;
  const cv::Mat* shown_ = nullptr;  // the frame on screen (the renderer's, until it draws again)
};

// Input (exactly one of --lcm-url and --log) and the headless outputs.
void add_input_options(CLI::App& app, Options& o) {
  auto* in = app.add_option_group("Input", "exactly one");
  in->add_option("--lcm-url", o.lcm_url,
                 "Live: subscribe to everything on this LCM URL (e.g. udpm://239.255.76.67:7667)");
  in->add_option("--log", o.log_path, "Play this LCM log")->check(CLI::ExistingFile);

  app.add_option("--png", o.png_path, "Headless: write the frame at --at (default: the log's end) as PNG")
      ->group("Headless");
  app.add_option("--video", o.video_path, "Headless: write the whole run as video (.mp4 or .avi)")->group("Headless");
  app.add_option("--at", o.at_s, "Log time [s after the first event]: the --png frame, or where the window starts")
      ->group("Headless");
  app.add_option("--fps", o.video.fps, "Video frames per second")->capture_default_str()->group("Headless");
  app.add_option("--speed", o.video.speed, "Seconds of log per second of video (and the window's starting speed)")
      ->capture_default_str()
      ->group("Headless");
  app.add_flag("--quiet", o.quiet, "No progress line or summary")->group("Headless");
}

void add_view_options(CLI::App& app, Options& o) {
  app.add_option("--size", o.size, "Frame size WIDTHxHEIGHT [px]")->capture_default_str()->group("View");
  app.add_option("--view", o.view, "World rectangle to show x0,y0,x1,y1 [m] (default: fit what is known)")
      ->delimiter(',')
      ->expected(4)
      ->group("View");
  app.add_option("--show", o.show, "Layers to show, comma-separated (" + layer_names() + ", all)")->group("View");
  app.add_option("--hide", o.hide, "Layers to hide, comma-separated")->group("View");
  app.add_option("--distance-scale", o.headless.render.distance_scale_m,
                 "Obstacle distances are coloured up to this [m]")
      ->capture_default_str()
      ->group("View");
  app.add_option("--robot-radius", o.robot_radius_m,
                 "Goal planning clearance radius [m] (the robot's footprint plus clearance, as the explorer: 0.17)")
      ->capture_default_str()
      ->group("View");
  app.add_option("--min-frontier-length", o.headless.map_layers.frontiers.min_length_m,
                 "Frontiers shorter than this are not drawn [m]")
      ->capture_default_str()
      ->group("View");
}

void add_channel_options(CLI::App& app, Options& o) {
  ViewerChannels& ch = o.headless.feeder.channels;
  app.add_option("--map-channel", ch.map, "occupancy_grid_t")->capture_default_str()->group("Channels");
  app.add_option("--particles-channel", ch.particles, "particles_t")->capture_default_str()->group("Channels");
  app.add_option("--hypotheses-channel", ch.hypotheses, "particles_t: global localization's hypotheses")
      ->capture_default_str()
      ->group("Channels");
  app.add_option("--slam-pose-channel", ch.slam_pose, "pose_xyt_t")->capture_default_str()->group("Channels");
  app.add_option("--odometry-channel", ch.odometry, "odometry_t")->capture_default_str()->group("Channels");
  app.add_option("--true-pose-channel", ch.true_pose, "pose_xyt_t")->capture_default_str()->group("Channels");
  app.add_option("--path-channel", ch.path, "robot_path_t (drawn; goals are published here)")
      ->capture_default_str()
      ->group("Channels");
  app.add_option("--exploration-channel", ch.exploration, "exploration_status_t")
      ->capture_default_str()
      ->group("Channels");
  app.add_option("--lidar-channel", ch.lidar, "lidar_t")->capture_default_str()->group("Channels");
}

// How lidar rays are placed, and the window's own options.
void add_lidar_and_window_options(CLI::App& app, Options& o) {
  app.add_option("--lidar-convention", o.lidar_convention, "Sensor angle direction (BotLab's lidars: clockwise)")
      ->check(CLI::IsMember({"clockwise", "counterclockwise"}))
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--ray-timing", o.ray_timing, "Ray times: logged, or spread over the scan period (as slam can)")
      ->check(CLI::IsMember({"logged", "spread"}))
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--ray-time-offset", o.ray_time_offset_s, "Spread timing: added to every ray time [s]")
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--scan-pose", o.scan_pose, "Whose poses place the rays: auto (SLAM, else truth, else odometry)")
      ->check(CLI::IsMember({"auto", "slam", "odometry", "truth"}))
      ->capture_default_str()
      ->group("Lidar");

  app.add_option("--quit-after", o.quit_after_s, "Window: quit after this many seconds (0: never)")
      ->capture_default_str()
      ->group("Window");
  app.add_flag("--paused", o.paused, "Window: start paused")->group("Window");
  app.add_option("--save-on-quit", o.save_on_quit, "Window: write the last frame as PNG when quitting")
      ->group("Window");
}

// The headless render, or the window (when there is a display). Returns the exit status.
int run(const Options& o) {
  if (!o.png_path.empty() || !o.video_path.empty()) return run_headless(o);
  if (const auto problem = display_problem()) {
    std::cerr << "botgui: error: " << *problem << ". Window mode needs a display; render headless instead:\n"
              << "  botgui --log FILE.log --png OUT.png [--at SECONDS]\n"
              << "  botgui --log FILE.log --video OUT.mp4 [--fps 10] [--speed 1]\n";
    return kExitError;
  }
  // Debian's OpenCV draws windows with Qt, whose default platform is X11 (xcb): a Wayland-only
  // session needs Qt's wayland platform (package qtwayland5) asked for explicitly.
  const char* x_display = std::getenv("DISPLAY");
  if ((!x_display || !*x_display) && !std::getenv("QT_QPA_PLATFORM")) ::setenv("QT_QPA_PLATFORM", "wayland", 0);
  WindowApp window(o);
  return window.run();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "botgui: BotLab's viewer: map, obstacle distances, frontiers, particles, poses and traces, path, exploration "
      "state, lidar; live from LCM or from a log, in a window or headless (--png, --video)"};
  Options o;
  add_input_options(app, o);
  add_view_options(app, o);
  add_channel_options(app, o);
  add_lidar_and_window_options(app, o);
  CLI11_PARSE(app, argc, argv);

  try {
    resolve(o);
  } catch (const std::exception& e) {
    std::cerr << "botgui: error: " << e.what() << "\n";
    return kExitUsage;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "botgui: error: " << e.what() << "\n";
    return kExitError;
  }
}
