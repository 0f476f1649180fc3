// `botlab twin --world W --config robot.toml --duration S --out DIR`: the robot's own programs,
// as `botlab robot` runs them from the same configuration, against an emulated robot: the
// firmware UF2 in rp2040js coupled to the simulator's robot in world W (the PIL plant; node
// tests/pil/harness/twin/board.mjs) with its USB data port on a pseudo-terminal for mbot_bridge,
// and the emulated RPLidar (sim/rplidar) on another, casting its rays in W from the robot's true
// pose. LCM is tcpq:// through a hub on 127.0.0.1 (twin/hub.mjs). Writes DIR/twin.log (every
// channel, TRUE_POSE included), DIR/map.map + map.png (the last SLAM_MAP) and DIR/report.json
// (map agreement with W, SLAM_POSE and ODOMETRY against the truth, real-time factor, rates).
// See sim/twin/README.md.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "botlab/apps/botlab_commands.hpp"
#include "botlab/apps/robot/robot_session.hpp"
#include "botlab/common/grid_image.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/common/statistics.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/robot/robot_config.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "sim/rplidar/emulator_runner.hpp"
#include "sim/twin/helper_process.hpp"
#include "sim/twin/truth_track.hpp"
#include "sim/twin/twin_report.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace rb = botlab::robot;
namespace tw = botlab::sim::twin;
namespace emu = botlab::sim::rplidar;
using botlab::Pose2;
using botlab::StampedPose2;
using botlab::TimestampUs;

constexpr int kUnavailable = 77;  // the emulator or the firmware image is missing (tests skip)
constexpr int kProgramNiceIncrement = 5;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

TimestampUs wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void say(const std::string& line) { std::fprintf(stderr, "botlab twin: %s\n", line.c_str()); }

struct TwinCli {
  std::string world;
  std::string config_path;
  double duration_s = 60.0;
  std::string out_dir;
  std::vector<double> start = {0, 0, 0};
  uint64_t seed = 1;
  std::string noise = "realistic";
  double square_side_m = 0.0;
  int square_loops = 1;
  std::string uf2, plant, pty, harness, node = "node";
  bool quiet = false;
};

// The helpers' default places: in this build (botlab is <build>/botlab/apps/botlab) and in the
// source tree.
struct HelperPaths {
  std::string uf2, plant, pty, harness, node;
};

HelperPaths default_paths(const TwinCli& c) {
  const fs::path build = fs::path(rb::self_directory()) / ".." / "..";
  HelperPaths p;
  p.uf2 = c.uf2.empty() ? (build / "mbot_firmware/rp2040/mbot_firmware.uf2").lexically_normal().string() : c.uf2;
  p.plant = c.plant.empty() ? (build / "tests/pil/plant/mbot-pil-plant").lexically_normal().string() : c.plant;
  p.pty = c.pty.empty() ? (build / "tests/pil/plant/mbot-pil-pty").lexically_normal().string() : c.pty;
  p.harness = c.harness.empty() ? std::string(BOTLAB_SOURCE_DIR) + "/tests/pil/harness" : c.harness;
  p.node = c.node;
  return p;
}

bool on_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// "" when everything the emulated robot needs is there, else what is missing and how to get it.
std::string missing_helpers(const HelperPaths& p) {
  if (!on_path(p.node)) return "node not found (Debian: apt-get install nodejs npm; scripts/setup.sh)";
  if (!fs::exists(fs::path(p.harness) / "node_modules/rp2040js/package.json")) {
    return "rp2040js is not installed: run `npm ci --prefix " + p.harness + "` (scripts/setup.sh does)";
  }
  if (!fs::exists(p.uf2)) return "no firmware image " + p.uf2 + " (needs arm-none-eabi-gcc: scripts/setup.sh)";
  if (!fs::exists(p.plant)) return "no PIL plant " + p.plant + " (build target mbot-pil-plant)";
  if (!fs::exists(p.pty)) return "no pty helper " + p.pty + " (build target mbot-pil-pty)";
  return "";
}

// What the twin gathers from the robot's LCM: everything to the log, the estimates for the report.
struct Recorder {
  std::unique_ptr<botlab::LogWriter> log;
  std::vector<StampedPose2> slam_poses;
  std::vector<StampedPose2> odometry;
  std::optional<lcmtypes::occupancy_grid_t> last_map;
  uint64_t lidar_scans = 0;
  TimestampUs first_lidar_us = 0, last_lidar_us = 0;
  int8_t exploration_state = -1;      // the latest EXPLORATION_STATUS
  int8_t exploration_end_state = -1;  // the first completed or failed one
  std::string exploration_history;    // the states in order, "exploring > returning home > ..."
  TimestampUs exploration_done_us = 0;

  void on(const lcm::ReceiveBuffer& rbuf, const std::string& channel) {
    const TimestampUs now = wall_us();
    const auto* bytes = static_cast<const uint8_t*>(rbuf.data);
    log->write(now, channel, std::vector<uint8_t>(bytes, bytes + rbuf.data_size));
    const int size = static_cast<int>(rbuf.data_size);
    if (channel == botlab::channels::kSlamPose) {
      lcmtypes::pose_xyt_t m{};
      if (m.decode(rbuf.data, 0, size) > 0) slam_poses.push_back(botlab::from_message(m));
    } else if (channel == botlab::channels::kOdometry) {
      lcmtypes::odometry_t m{};
      if (m.decode(rbuf.data, 0, size) > 0) odometry.push_back({m.utime, Pose2{m.x, m.y, m.theta}});
    } else if (channel == botlab::channels::kSlamMap) {
      lcmtypes::occupancy_grid_t m;
      if (m.decode(rbuf.data, 0, size) > 0) last_map = std::move(m);
    } else if (channel == botlab::channels::kLidar) {
      if (lidar_scans++ == 0) first_lidar_us = now;
      last_lidar_us = now;
    } else if (channel == botlab::channels::kExplorationStatus) {
      lcmtypes::exploration_status_t m{};
      if (m.decode(rbuf.data, 0, size) > 0) {
        if (m.state != exploration_state) {
          exploration_history += (exploration_history.empty() ? "" : " > ") + std::to_string(m.state);
        }
        exploration_state = m.state;
        const bool done = m.state == lcmtypes::exploration_status_t::STATE_COMPLETED_EXPLORATION ||
                          m.state == lcmtypes::exploration_status_t::STATE_FAILED_EXPLORATION;
        if (done && exploration_done_us == 0) {
          exploration_done_us = now;
          exploration_end_state = m.state;
        }
      }
    }
  }
};

// The emulated robot's side, in a thread of its own: the board's truth lines into the track
// (and a queue for TRUE_POSE), and the lidar emulator stepped on its wall-clock timing.
class PlantThread {
 public:
  // speed_path: the board's speed lines are kept there (emulated s, wall s, slipped s).
  PlantThread(tw::HelperProcess& board, emu::EmulatorRunner& lidar, tw::TruthTrack& truth,
              const std::string& speed_path)
      : board_(board), lidar_(lidar), truth_(truth), speed_log_(speed_path), thread_([this] { run(); }) {}
  ~PlantThread() { join(); }

  void join() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<StampedPose2> take_truth() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<StampedPose2> out;
    out.swap(pending_);
    return out;
  }
  bool board_ended() const { return board_ended_; }
  double emulated_s() const { return emulated_s_; }
  double board_wall_s() const { return board_wall_s_; }
  double slipped_s() const { return slipped_s_; }
  int speed_lines() const { return speed_lines_; }

 private:
  void run() {
    TimestampUs next_wake = 0;
    constexpr TimestampUs kLatencyUs = 1000;  // the emulator program's default burst period
    while (!stop_) {
      const TimestampUs now = wall_us();
      if (now >= next_wake) {
        lidar_.step(now);
        next_wake = std::max(lidar_.next_step_time(), now + kLatencyUs);
      }
      pollfd fds[2] = {{lidar_.fd(), POLLIN, 0}, {board_.stdout_fd(), POLLIN, 0}};
      const TimestampUs wait = std::clamp<TimestampUs>(next_wake - wall_us(), 0, 20'000);
      timespec ts{0, static_cast<long>(wait * 1000)};
      if (ppoll(fds, 2, &ts, nullptr) <= 0) continue;
      if (fds[0].revents & POLLIN) next_wake = 0;  // a request: answer it now
      if (fds[1].revents & (POLLIN | POLLHUP)) read_board();
    }
  }

  void read_board() {
    const std::vector<std::string> lines = board_.read_lines(0);
    if (lines.empty() && board_.stdout_fd() < 0) board_ended_ = true;
    std::vector<StampedPose2> fresh;
    for (const std::string& line : lines) {
      std::istringstream in(line);
      std::string kind;
      in >> kind;
      if (kind == "truth") {
        TimestampUs t = 0, plant_us = 0;
        Pose2 p;
        if (in >> t >> plant_us >> p.x >> p.y >> p.theta && truth_.add(t, p)) fresh.push_back({t, p});
      } else if (kind == "speed") {
        double e = 0, w = 0, slipped = 0;
        speed_log_ << line.substr(6) << "\n" << std::flush;
        if (in >> e >> w >> slipped) {
          emulated_s_ = e;
          board_wall_s_ = w;
          slipped_s_ = slipped;
          ++speed_lines_;
        }
      } else if (kind == "done") {
        done_line_ = line;
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.insert(pending_.end(), fresh.begin(), fresh.end());
  }

  tw::HelperProcess& board_;
  emu::EmulatorRunner& lidar_;
  tw::TruthTrack& truth_;
  std::mutex mutex_;
  std::vector<StampedPose2> pending_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> board_ended_{false};
  std::atomic<double> emulated_s_{0.0};
  std::atomic<double> board_wall_s_{0.0};
  std::atomic<double> slipped_s_{0.0};
  std::atomic<int> speed_lines_{0};
  std::string done_line_;
  std::ofstream speed_log_;
  std::thread thread_;  // last: starts once the rest is ready
};

nlohmann::json to_json(const tw::PoseErrors& e) {
  return {{"compared", e.compared},
          {"rms_position_m", e.rms_position_m},
          {"max_position_m", e.max_position_m},
          {"final_position_m", e.final_position_m},
          {"rms_heading_rad", e.rms_heading_rad},
          {"max_heading_rad", e.max_heading_rad}};
}

nlohmann::json to_json(const botlab::evaluation::MapAgreement& m) {
  return {{"agreement", m.agreement()},
          {"known_in_both", m.known_in_both},
          {"occupied_in_both", m.occupied_in_both},
          {"free_in_both", m.free_in_both},
          {"map_occupied_world_free", m.a_occupied_b_free},
          {"map_free_world_occupied", m.a_free_b_occupied}};
}

// key=value words of a helper's "done" line.
std::map<std::string, std::string> key_values(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::istringstream in(line);
  for (std::string word; in >> word;) {
    const auto eq = word.find('=');
    if (eq != std::string::npos) kv[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return kv;
}

double number_or(const std::map<std::string, std::string>& kv, const std::string& key, double fallback) {
  const auto it = kv.find(key);
  if (it == kv.end()) return fallback;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return fallback;
  }
}

pid_t spawn_logged(const std::vector<std::string>& words, const std::string& output) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<std::string> copy = words;
  std::vector<char*> argv;
  for (auto& w : copy) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int r = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return r == 0 ? pid : -1;
}

std::string pose_text(const Pose2& p) {
  char text[96];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", p.x, p.y, p.theta);
  return text;
}

// Wall seconds since the twin started.
struct WallClock {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

std::string wait_for_hub(tw::HelperProcess& hub, const fs::path& out) {
  const auto url_word = hub.wait_for("lcm ", 20.0);
  if (!url_word) throw std::runtime_error("the LCM hub did not start (" + (out / "hub.err").string() + ")");
  return *url_word;
}

std::string wait_for_board(tw::HelperProcess& board, const fs::path& out) {
  const auto board_device = board.wait_for("board ", 60.0);
  if (!board_device) {
    throw std::runtime_error("the emulated board did not start: " + board.exit_description() + " (" +
                             (out / "board.err").string() + ")");
  }
  return *board_device;
}

emu::EmulatorOptions lidar_emulator_options(const rb::ProgramConfig& lidar_config, uint64_t seed) {
  emu::EmulatorOptions o;
  o.model = lidar_config.baud > 115200 ? emu::DeviceModel::kA2 : emu::DeviceModel::kA1;
  o.baud = lidar_config.baud;
  o.seed = seed;
  return o;
}

// The emulated robot, started in this order: the LCM hub, the board (its data port's pty), then
// the lidar (its own pty), casting its rays from the board's true pose (`start` until the first).
struct EmulatedRobot {
  EmulatedRobot(const TwinCli& c, const HelperPaths& paths, const fs::path& out, const Pose2& start,
                const botlab::OccupancyGrid& world, const rb::ProgramConfig& lidar_config)
      : hub("hub", {paths.node, paths.harness + "/twin/hub.mjs"}, (out / "hub.err").string()),
        lcm_url(wait_for_hub(hub, out)),
        board("board",
              {paths.node, paths.harness + "/twin/board.mjs", "--uf2", paths.uf2, "--plant", paths.plant, "--pty",
               paths.pty, "--world", c.world, "--start", pose_text(start), "--seed", std::to_string(c.seed), "--noise",
               c.noise},
              (out / "board.err").string()),
        board_device(wait_for_board(board, out)),
        lidar_world(world),
        lidar_log(out / "lidar_emulator.log"),
        lidar(
            lidar_emulator_options(lidar_config, c.seed), lidar_world,
            [this, start](TimestampUs t) { return truth.at(t).value_or(start); }, "",
            [this](const std::string& line) { lidar_log << line << "\n"
                                                        << std::flush; }, wall_us()) {}

  tw::HelperProcess hub;
  const std::string lcm_url;
  tw::HelperProcess board;
  const std::string board_device;
  tw::TruthTrack truth;
  const botlab::sim::World lidar_world;
  std::ofstream lidar_log;
  emu::EmulatorRunner lidar;
};

// The robot's configuration with the emulated devices and the twin's LCM; SLAM starts at `start`.
void wire_config(rb::RobotConfig& config, const EmulatedRobot& robot, const fs::path& out, const Pose2& start) {
  config.lcm_url = robot.lcm_url;
  config.program("bridge").device = robot.board_device;
  config.program("lidar").device = robot.lidar.device_path();
  config.log_dir = (out / "programs").string();
  if (config.program("logger").enabled) {
    say("the configuration's logger is left out: the twin writes every channel to " + (out / "twin.log").string());
    config.program("logger").enabled = false;
  }
  if (start.x != 0 || start.y != 0 || start.theta != 0) {
    auto& slam_options = config.program("slam").options;
    for (const std::string& w : {std::string("--initial-pose"), std::to_string(start.x), std::to_string(start.y),
                                 std::to_string(start.theta)}) {
      slam_options.push_back(w);
    }
  }
}

// Speed lines of the board in a row with no new slip.
class SlipWatch {
 public:
  explicit SlipWatch(const PlantThread& plant) : lines_seen_(plant.speed_lines()), slipped_seen_(plant.slipped_s()) {}
  int steady_lines(const PlantThread& plant) {
    if (plant.speed_lines() != lines_seen_) {
      lines_seen_ = plant.speed_lines();
      steady_lines_ = plant.slipped_s() == slipped_seen_ ? steady_lines_ + 1 : 0;
      slipped_seen_ = plant.slipped_s();
    }
    return steady_lines_;
  }

 private:
  int lines_seen_;
  double slipped_seen_;
  int steady_lines_ = 0;
};

// The board first runs on its own until it keeps up with the wall clock (node compiles the
// emulator as it goes, so its first seconds are slow): a second with no slip, at most 20 s.
void warm_up_board(const PlantThread& plant, tw::HelperProcess& board, const WallClock& clock) {
  const double give_up_s = clock.elapsed_s() + 20.0;
  SlipWatch watch(plant);
  int steady_lines = 0;
  while (steady_lines < 2 && clock.elapsed_s() < give_up_s && !g_stop && board.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    steady_lines = watch.steady_lines(plant);
  }
  char text[128];
  std::snprintf(text, sizeof text, "board warmed up: %.1f s emulated, %.2f s slipped", plant.emulated_s(),
                plant.slipped_s());
  say(text);
}

// When the robot may move: once SLAM has published for 2 s and the board has not slipped for 2
// speed lines, or 20 s after the start.
class MotionGate {
 public:
  explicit MotionGate(const PlantThread& plant) : plant_(plant), watch_(plant) {}
  bool open(bool slam_pose_seen, double elapsed_s) {
    if (first_slam_pose_us_ == 0 && slam_pose_seen) first_slam_pose_us_ = wall_us();
    const int steady_lines = watch_.steady_lines(plant_);
    const bool slam_running = first_slam_pose_us_ > 0 && wall_us() - first_slam_pose_us_ > 2'000'000;
    return (slam_running && steady_lines >= 2) || elapsed_s > 20.0;
  }

 private:
  const PlantThread& plant_;
  SlipWatch watch_;
  TimestampUs first_slam_pose_us_ = 0;
};

// --square: drive_square, started once the robot may move, stopped at the end.
class SquareDrive {
 public:
  SquareDrive(const TwinCli& c, const std::string& lcm_url, const Pose2& start, const fs::path& out)
      : c_(c),
        lcm_url_(lcm_url),
        start_(start),
        log_path_((out / "programs" / "drive_square.log").string()),
        program_(rb::resolve_program("drive_square", rb::self_directory())) {}

  void poll(bool moving) {
    if (c_.square_side_m > 0 && moving && pid_ < 0 && status_ < 0) {
      pid_ =
          spawn_logged({program_, "--lcm-url", lcm_url_, "--side", std::to_string(c_.square_side_m), "--loops",
                        std::to_string(c_.square_loops), "--start",
                        std::to_string(start_.x) + "," + std::to_string(start_.y) + "," + std::to_string(start_.theta)},
                       log_path_);
      if (pid_ < 0) throw std::runtime_error("cannot run " + program_);
      say("drive_square: a " + std::to_string(c_.square_side_m) + " m square, " + std::to_string(c_.square_loops) +
          " loop(s)");
    }
    if (pid_ > 0 && waitpid(pid_, &status_, WNOHANG) == pid_) pid_ = -1;
  }
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, &status_, 0);
    }
  }

 private:
  const TwinCli& c_;
  const std::string lcm_url_;
  const Pose2 start_;
  const std::string log_path_;
  const std::string program_;
  pid_t pid_ = -1;
  int status_ = -1;
};

// How the run ended, and when the robot began to move.
struct RunOutcome {
  std::string end_reason = "duration reached";
  bool ok = true;
  double motion_start_s = -1.0;      // session seconds; -1: never moved
  double slipped_at_motion_s = 0.0;  // the board's slip [s] when motion began
};

// "" while the board and the hub run, else which one stopped and how.
std::string helper_failure(EmulatedRobot& robot, const PlantThread& plant, const fs::path& out) {
  if (plant.board_ended() || !robot.board.running()) {
    return "the emulated board stopped: " + robot.board.exit_description() + " (" + (out / "board.err").string() + ")";
  }
  if (!robot.hub.running()) return "the LCM hub stopped: " + robot.hub.exit_description();
  return "";
}

// Steps the robot's programs and relays the truth as TRUE_POSE until the duration, the end of
// exploration, a signal or a failure.
RunOutcome run_robot(rb::RobotSession& session, EmulatedRobot& robot, PlantThread& plant, const Recorder& recorder,
                     SquareDrive& square, const WallClock& clock, double duration_s, const fs::path& out) {
  RunOutcome r;
  MotionGate gate(plant);
  bool moving = false;
  while (true) {
    if (g_stop) {
      r.end_reason = "interrupted";
      break;
    }
    if (!session.step(10)) {
      r.ok = false;
      r.end_reason = "program failure: " + session.supervisor().failure();
      break;
    }
    for (const StampedPose2& t : plant.take_truth()) {
      const lcmtypes::pose_xyt_t m = botlab::to_pose_message(t);
      session.lcm().publish(botlab::channels::kTruePose, &m);
    }
    if (const std::string failure = helper_failure(robot, plant, out); !failure.empty()) {
      r.ok = false;
      r.end_reason = failure;
      break;
    }
    if (!moving && gate.open(!recorder.slam_poses.empty(), session.elapsed_s())) {
      moving = true;
      r.motion_start_s = session.elapsed_s();
      r.slipped_at_motion_s = plant.slipped_s();
      char text[128];
      std::snprintf(text, sizeof text, "motion from %.1f s (board slipped %.2f s so far)", r.motion_start_s,
                    plant.slipped_s());
      say(text);
      session.start_held();
    }
    square.poll(moving);
    if (recorder.exploration_done_us > 0 && wall_us() - recorder.exploration_done_us > 2'000'000) {
      r.end_reason = "exploration ended";
      break;
    }
    if (clock.elapsed_s() >= duration_s) break;
  }
  return r;
}

// The "done ..." line among a helper's last lines ("" when it printed none).
std::string done_line(const std::vector<std::string>& lines) {
  std::string done;
  for (const std::string& line : lines) {
    if (line.rfind("done ", 0) == 0) done = line;
  }
  return done;
}

struct ProgramReport {
  std::string name;
  int starts = 0;
  std::string state;
  std::string last_exit;
};

// What report.json holds (and the closing line says).
struct TwinReport {
  std::string world, config, noise, end_reason;
  Pose2 start;
  uint64_t seed = 0;
  bool ok = true;
  double wall_time_s = 0.0, emulated_time_s = 0.0, real_time_factor = 0.0;
  double board_max_lag_ms = -1, board_slipped_s = -1, board_command_timeouts = -1, driven_m = -1;
  std::string board_done, hub_done;  // the helpers' "done ..." lines
  size_t truth_samples = 0;
  std::optional<Pose2> final_true_pose;
  double final_distance_to_start_m = 0.0;  // with final_true_pose
  double motion_start_s = -1.0;
  // A stall of the emulation while the robot moves jumps the board's clock at the next time sync
  // (gyro rates integrated over the jump, odometry out of step with the lidar): runs that slipped
  // more than 0.5 s after motion began measure the machine's load more than the robot.
  double board_slipped_while_moving_s = 0.0;
  bool timing_ok = true;
  bool board_time_synced = false;
  tw::PoseErrors slam_errors, odometry_errors;
  uint64_t lidar_scans = 0, lidar_unplugs = 0, lidar_overflow_bytes = 0;
  double lidar_scan_rate_hz = 0.0;
  size_t slam_poses_matched = 0;
  double slam_lag_p50_ms = 0.0, slam_lag_p90_ms = 0.0;
  std::vector<ProgramReport> programs;
  // exploration_status_t's STATE_* numbers: 0 initializing, 1 exploring, 2 returning home,
  // 3 completed, 4 failed; the first completed or failed one, else the latest.
  std::optional<int> exploration_state;
  std::string exploration_states;  // the states in order, "1 > 2 > 3"
  std::optional<tw::MapMeasures> map;
  std::string map_text = "no SLAM_MAP received";
};

// The helpers' numbers: from their "done" lines, else the plant thread's last speed line.
void add_board_numbers(TwinReport& r, const PlantThread& plant, const RunOutcome& outcome) {
  const auto board_kv = key_values(r.board_done);
  r.emulated_time_s = number_or(board_kv, "emulated_s", plant.emulated_s());
  const double board_wall_s = number_or(board_kv, "wall_s", plant.board_wall_s());
  r.real_time_factor = board_wall_s > 0 ? r.emulated_time_s / board_wall_s : 0.0;
  r.board_max_lag_ms = number_or(board_kv, "max_lag_ms", -1);
  r.board_slipped_s = number_or(board_kv, "slipped_s", -1);
  r.board_slipped_while_moving_s =
      outcome.motion_start_s >= 0 ? number_or(board_kv, "slipped_s", plant.slipped_s()) - outcome.slipped_at_motion_s
                                  : 0.0;
  r.timing_ok = r.board_slipped_while_moving_s <= 0.5;
  r.board_time_synced = number_or(board_kv, "time_synced", -1) == 1;
  r.board_command_timeouts = number_or(board_kv, "command_timeouts", -1);
  r.driven_m = number_or(board_kv, "path_m", -1);
}

// The estimates against the truth, the lidar's rate, SLAM's lag, the programs, exploration.
void add_robot_measures(TwinReport& r, const Recorder& recorder, const std::vector<StampedPose2>& truth_samples,
                        const EmulatedRobot& robot, const rb::RobotSession& session) {
  r.truth_samples = truth_samples.size();
  if (!truth_samples.empty()) {
    r.final_true_pose = truth_samples.back().pose;
    r.final_distance_to_start_m = botlab::distance(*r.final_true_pose, r.start);
  }
  r.slam_errors = tw::pose_errors(recorder.slam_poses, truth_samples);
  r.odometry_errors = tw::pose_errors(recorder.odometry, truth_samples, r.start);
  const double lidar_span_s = 1e-6 * static_cast<double>(recorder.last_lidar_us - recorder.first_lidar_us);
  r.lidar_scans = recorder.lidar_scans;
  r.lidar_scan_rate_hz = recorder.lidar_scans > 1 ? static_cast<double>(recorder.lidar_scans - 1) / lidar_span_s : 0.0;
  r.lidar_unplugs = robot.lidar.unplugs();
  r.lidar_overflow_bytes = robot.lidar.overflow_bytes();
  const std::vector<double>& lags = session.status().slam_lags_s();
  r.slam_poses_matched = lags.size();
  r.slam_lag_p50_ms = lags.empty() ? 0.0 : 1000.0 * *botlab::percentile(lags, 0.5);
  r.slam_lag_p90_ms = lags.empty() ? 0.0 : 1000.0 * *botlab::percentile(lags, 0.9);
  for (const auto& p : session.supervisor().programs()) {
    r.programs.push_back({p.spec.name, p.starts, rb::to_string(p.state), p.last_exit});
  }
  if (recorder.exploration_state >= 0) {
    r.exploration_state =
        recorder.exploration_end_state >= 0 ? recorder.exploration_end_state : recorder.exploration_state;
    r.exploration_states = recorder.exploration_history;
  }
}

// The last SLAM_MAP against the world, written as DIR/map.map and DIR/map.png.
void add_map(TwinReport& r, const Recorder& recorder, const botlab::OccupancyGrid& world, const fs::path& out) {
  if (!recorder.last_map) return;
  std::string error;
  const auto grid = botlab::grid_from_message(*recorder.last_map, &error);
  if (!grid) {
    r.map_text = "bad SLAM_MAP: " + error;
    return;
  }
  r.map = tw::map_measures(*grid, world);
  botlab::write_map_file(*grid, (out / "map.map").string());
  botlab::write_png(botlab::render_grid(*grid), (out / "map.png").string());
  char text[160];
  std::snprintf(text, sizeof text,
                "map agreement %.1f%% (%llu cells known in both), %.1f%% of the world's free cells known",
                100.0 * r.map->agreement.agreement(), static_cast<unsigned long long>(r.map->agreement.known_in_both),
                100.0 * r.map->world_free_known_fraction);
  r.map_text = text;
}

nlohmann::json to_json(const TwinReport& r) {
  nlohmann::json j;
  j["world"] = r.world;
  j["config"] = r.config;
  j["start"] = {r.start.x, r.start.y, r.start.theta};
  j["seed"] = r.seed;
  j["noise"] = r.noise;
  j["end_reason"] = r.end_reason;
  j["ok"] = r.ok;
  j["wall_time_s"] = r.wall_time_s;
  j["emulated_time_s"] = r.emulated_time_s;
  j["real_time_factor"] = r.real_time_factor;
  j["board_max_lag_ms"] = r.board_max_lag_ms;
  j["board"] = r.board_done;
  j["hub"] = r.hub_done;
  j["truth_samples"] = r.truth_samples;
  if (r.final_true_pose) {
    j["final_true_pose"] = {r.final_true_pose->x, r.final_true_pose->y, r.final_true_pose->theta};
    j["final_distance_to_start_m"] = r.final_distance_to_start_m;
  }
  j["board_slipped_s"] = r.board_slipped_s;
  j["motion_start_s"] = r.motion_start_s;
  j["board_slipped_while_moving_s"] = r.board_slipped_while_moving_s;
  j["timing_ok"] = r.timing_ok;
  j["board_time_synced"] = r.board_time_synced;
  j["board_command_timeouts"] = r.board_command_timeouts;
  j["driven_m"] = r.driven_m;
  j["slam_pose_vs_truth"] = to_json(r.slam_errors);
  j["odometry_vs_truth"] = to_json(r.odometry_errors);
  j["lidar"] = {{"scans", r.lidar_scans},
                {"scan_rate_hz", r.lidar_scan_rate_hz},
                {"emulator_unplugs", r.lidar_unplugs},
                {"emulator_overflow_bytes", r.lidar_overflow_bytes}};
  j["slam_lag_ms"] = {{"poses_matched", r.slam_poses_matched}, {"p50", r.slam_lag_p50_ms}, {"p90", r.slam_lag_p90_ms}};
  nlohmann::json programs = nlohmann::json::array();
  for (const ProgramReport& p : r.programs) {
    programs.push_back({{"name", p.name}, {"starts", p.starts}, {"state", p.state}, {"last_exit", p.last_exit}});
  }
  j["programs"] = programs;
  if (r.exploration_state) {
    j["exploration_state"] = *r.exploration_state;
    j["exploration_states"] = r.exploration_states;
  }
  if (r.map) {
    j["map"] = {{"vs_world", to_json(r.map->agreement)},
                {"vs_world_aligned", to_json(r.map->aligned.agreement)},
                {"alignment", {r.map->aligned.a_to_b.x, r.map->aligned.a_to_b.y, r.map->aligned.a_to_b.theta}},
                {"world_free_known_fraction", r.map->world_free_known_fraction}};
  }
  return j;
}

std::string summary_line(const TwinReport& r, const fs::path& out) {
  char summary[512];
  std::snprintf(
      summary, sizeof summary,
      "%.1f s wall, %.1f s emulated (%.2f x real time); %s; SLAM_POSE vs truth rms %.3f m / %.3f rad "
      "(max %.3f m, %zu poses); odometry rms %.3f m; lidar %.2f Hz; wrote %s/{twin.log,map.map,map.png,report.json}",
      r.wall_time_s, r.emulated_time_s, r.real_time_factor, r.map_text.c_str(), r.slam_errors.rms_position_m,
      r.slam_errors.rms_heading_rad, r.slam_errors.max_position_m, r.slam_errors.compared,
      r.odometry_errors.rms_position_m, r.lidar_scan_rate_hz, out.string().c_str());
  return summary;
}

int run_twin(const TwinCli& c) {
  const HelperPaths paths = default_paths(c);
  if (const std::string missing = missing_helpers(paths); !missing.empty()) {
    say("unavailable: " + missing);
    return kUnavailable;
  }
  const Pose2 start{c.start[0], c.start[1], c.start[2]};
  const botlab::OccupancyGrid world = botlab::read_map_file(c.world);
  rb::RobotConfig config = c.config_path.empty() ? rb::default_robot_config() : rb::read_robot_config(c.config_path);
  const fs::path out(c.out_dir);
  fs::create_directories(out);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  const WallClock clock;

  // Wire: the emulated robot, the robot's programs on it, the recorder of their LCM.
  EmulatedRobot robot(c, paths, out, start, world, config.program("lidar"));
  wire_config(config, robot, out, start);
  say("world " + c.world + ", start " + pose_text(start) + ", LCM " + robot.lcm_url + ", board " + robot.board_device +
      ", lidar " + robot.lidar.device_path() + "; output in " + out.string());
  Recorder recorder;
  recorder.log = std::make_unique<botlab::LogWriter>((out / "twin.log").string());
  rb::RobotSession session(
      config, c.quiet ? rb::RobotSession::Log([](const std::string&) {}) : rb::RobotSession::Log(say),
      [&](const lcm::ReceiveBuffer& rbuf, const std::string& channel, double) { recorder.on(rbuf, channel); });
  if (c.quiet) session.set_status_sink([](const std::string&) {});
  PlantThread plant(robot.board, robot.lidar, robot.truth, (out / "board_speed.txt").string());
  warm_up_board(plant, robot.board, clock);
  // The emulated devices do not share a robot's CPU: the robot's programs run nicer than them.
  session.set_program_nice_increment(kProgramNiceIncrement);
  // What moves the robot (exploration; the square below) waits until the others run and the
  // board keeps up again: a stall while the robot spins would jump the board's clock at the next
  // time sync (sim/twin/README.md, "Time").
  session.start({"exploration"});

  // Run.
  SquareDrive square(c, robot.lcm_url, start, out);
  const RunOutcome outcome = run_robot(session, robot, plant, recorder, square, clock, c.duration_s, out);
  say("ending: " + outcome.end_reason);
  session.stop();
  square.stop();
  plant.join();
  TwinReport report;
  report.board_done = done_line(robot.board.stop(10.0));
  report.hub_done = done_line(robot.hub.stop(3.0));
  recorder.log->flush();
  report.wall_time_s = clock.elapsed_s();

  // Report.
  report.world = c.world;
  report.config = c.config_path.empty() ? "(defaults)" : c.config_path;
  report.start = start;
  report.seed = c.seed;
  report.noise = c.noise;
  report.end_reason = outcome.end_reason;
  report.ok = outcome.ok;
  report.motion_start_s = outcome.motion_start_s;
  add_board_numbers(report, plant, outcome);
  add_robot_measures(report, recorder, robot.truth.samples(), robot, session);
  add_map(report, recorder, world, out);
  std::ofstream(out / "report.json") << to_json(report).dump(2) << "\n";
  say(summary_line(report, out));
  return outcome.ok ? 0 : 1;
}

}  // namespace

std::function<int()> botlab::cli::add_twin_command(CLI::App& app) {
  auto c = std::make_shared<TwinCli>();
  CLI::App* cmd =
      app.add_subcommand("twin",
                         "The robot's programs, as `botlab robot` runs them from the same configuration, against an "
                         "emulated robot: the firmware UF2 in rp2040js on the simulator's robot in a world, and the "
                         "emulated RPLidar, each on a pseudo-terminal; LCM over tcpq to a hub on 127.0.0.1. Writes "
                         "twin.log, map.map, map.png and report.json. Exit 0 when the run ended as planned, 1 on a "
                         "failure, 77 when the emulator or the firmware image is unavailable");
  cmd->add_option("--world", c->world, "World: a BotLab .map")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config", c->config_path, "Robot configuration (as for botlab robot; devices and URL replaced)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", c->duration_s, "Wall seconds to run (less when exploration ends first)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", c->out_dir, "Output directory")->required();
  cmd->add_option("--start", c->start, "Start pose x,y,theta in the world [m, m, rad]")->delimiter(',')->expected(3);
  cmd->add_option("--seed", c->seed, "Seed of the plant's and the lidar's noise")->capture_default_str();
  cmd->add_option("--noise", c->noise, "Plant noise preset")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  cmd->add_option("--square", c->square_side_m,
                  "Drive a square of this side [m] (drive_square -> motion_controller) once SLAM runs")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--square-loops", c->square_loops, "Times around the square")->check(CLI::Range(1, 100));
  cmd->add_option("--uf2", c->uf2, "Firmware image (default: this build's)");
  cmd->add_option("--plant", c->plant, "mbot-pil-plant (default: this build's)");
  cmd->add_option("--pty", c->pty, "mbot-pil-pty (default: this build's)");
  cmd->add_option("--harness", c->harness, "The PIL harness directory (default: the source tree's tests/pil/harness)");
  cmd->add_option("--node", c->node, "Node.js")->capture_default_str();
  cmd->add_flag("--quiet", c->quiet, "No status lines");
  return [c, cmd]() -> int {
    if (!cmd->parsed()) return -1;
    try {
      return run_twin(*c);
    } catch (const std::exception& e) {
      std::cerr << "botlab twin: error: " << e.what() << "\n";
      return 1;
    }
  };
}
