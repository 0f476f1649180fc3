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

constexpr int kUnavailable = 77;
constexpr int kProgramNiceIncrement = 5;  // the emulator or the firmware image is missing (tests skip)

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
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };

  // The LCM hub, then the board (its data port's pty), then the lidar (its own pty).
  tw::HelperProcess hub("hub", {paths.node, paths.harness + "/twin/hub.mjs"}, (out / "hub.err").string());
  const auto url_word = hub.wait_for("lcm ", 20.0);
  if (!url_word) throw std::runtime_error("the LCM hub did not start (" + (out / "hub.err").string() + ")");
  const std::string lcm_url = *url_word;
  char start_text[96];
  std::snprintf(start_text, sizeof start_text, "%.17g,%.17g,%.17g", start.x, start.y, start.theta);
  tw::HelperProcess board(
      "board",
      {paths.node, paths.harness + "/twin/board.mjs", "--uf2", paths.uf2, "--plant", paths.plant, "--pty", paths.pty,
       "--world", c.world, "--start", start_text, "--seed", std::to_string(c.seed), "--noise", c.noise},
      (out / "board.err").string());
  const auto board_device = board.wait_for("board ", 60.0);
  if (!board_device) {
    throw std::runtime_error("the emulated board did not start: " + board.exit_description() + " (" +
                             (out / "board.err").string() + ")");
  }
  tw::TruthTrack truth;
  rb::ProgramConfig& lidar_config = config.program("lidar");
  emu::EmulatorOptions lidar_options;
  lidar_options.model = lidar_config.baud > 115200 ? emu::DeviceModel::kA2 : emu::DeviceModel::kA1;
  lidar_options.baud = lidar_config.baud;
  lidar_options.seed = c.seed;
  const botlab::sim::World lidar_world(world);
  std::ofstream lidar_log(out / "lidar_emulator.log");
  emu::EmulatorRunner lidar(
      lidar_options, lidar_world, [&](TimestampUs t) { return truth.at(t).value_or(start); }, "",
      [&](const std::string& line) { lidar_log << line << "\n"
                                               << std::flush; }, wall_us());

  // The robot's configuration with the emulated devices and the twin's LCM.
  config.lcm_url = lcm_url;
  config.program("bridge").device = *board_device;
  lidar_config.device = lidar.device_path();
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
  say("world " + c.world + ", start " + start_text + ", LCM " + lcm_url + ", board " + *board_device + ", lidar " +
      lidar.device_path() + "; output in " + out.string());

  Recorder recorder;
  recorder.log = std::make_unique<botlab::LogWriter>((out / "twin.log").string());
  rb::RobotSession session(
      config, c.quiet ? rb::RobotSession::Log([](const std::string&) {}) : rb::RobotSession::Log(say),
      [&](const lcm::ReceiveBuffer& rbuf, const std::string& channel, double) { recorder.on(rbuf, channel); });
  if (c.quiet) session.set_status_sink([](const std::string&) {});
  PlantThread plant(board, lidar, truth, (out / "board_speed.txt").string());
  // The board first runs on its own until it keeps up with the wall clock (node compiles the
  // emulator as it goes, so its first seconds are slow): a second with no slip, at most 20 s.
  {
    const double give_up_s = wall_elapsed_s() + 20.0;
    int lines_seen = plant.speed_lines();
    double slipped_seen = plant.slipped_s();
    int steady_lines = 0;
    while (steady_lines < 2 && wall_elapsed_s() < give_up_s && !g_stop && board.running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (plant.speed_lines() == lines_seen) continue;
      lines_seen = plant.speed_lines();
      steady_lines = plant.slipped_s() == slipped_seen ? steady_lines + 1 : 0;
      slipped_seen = plant.slipped_s();
    }
    char text[128];
    std::snprintf(text, sizeof text, "board warmed up: %.1f s emulated, %.2f s slipped", plant.emulated_s(),
                  plant.slipped_s());
    say(text);
  }
  // The emulated devices do not share a robot's CPU: the robot's programs run nicer than them.
  session.set_program_nice_increment(kProgramNiceIncrement);
  // What moves the robot (exploration; the square below) waits until the others run and the
  // board keeps up again: a stall while the robot spins would jump the board's clock at the next
  // time sync (sim/twin/README.md, "Time").
  session.start({"exploration"});

  std::string end_reason = "duration reached";
  bool ok = true;
  pid_t square_pid = -1;
  int square_status = -1;
  const std::string drive_square = rb::resolve_program("drive_square", rb::self_directory());
  TimestampUs first_slam_pose_us = 0;
  bool moving = false;
  double motion_start_s = -1.0;
  double slipped_at_motion_s = 0.0;
  int steady_lines_seen = plant.speed_lines();
  int steady_lines = 0;
  double steady_slipped = plant.slipped_s();
  while (true) {
    if (g_stop) {
      end_reason = "interrupted";
      break;
    }
    if (!session.step(10)) {
      ok = false;
      end_reason = "program failure: " + session.supervisor().failure();
      break;
    }
    for (const StampedPose2& t : plant.take_truth()) {
      const lcmtypes::pose_xyt_t m = botlab::to_pose_message(t);
      session.lcm().publish(botlab::channels::kTruePose, &m);
    }
    if (plant.board_ended() || !board.running()) {
      ok = false;
      end_reason =
          "the emulated board stopped: " + board.exit_description() + " (" + (out / "board.err").string() + ")";
      break;
    }
    if (!hub.running()) {
      ok = false;
      end_reason = "the LCM hub stopped: " + hub.exit_description();
      break;
    }
    if (first_slam_pose_us == 0 && !recorder.slam_poses.empty()) first_slam_pose_us = wall_us();
    // Motion once SLAM has published for 2 s and the board has not slipped for 2 s (or 20 s on).
    if (!moving) {
      if (plant.speed_lines() != steady_lines_seen) {
        steady_lines_seen = plant.speed_lines();
        steady_lines = plant.slipped_s() == steady_slipped ? steady_lines + 1 : 0;
        steady_slipped = plant.slipped_s();
      }
      const bool slam_running = first_slam_pose_us > 0 && wall_us() - first_slam_pose_us > 2'000'000;
      if ((slam_running && steady_lines >= 2) || session.elapsed_s() > 20.0) {
        moving = true;
        motion_start_s = session.elapsed_s();
        slipped_at_motion_s = plant.slipped_s();
        char text[128];
        std::snprintf(text, sizeof text, "motion from %.1f s (board slipped %.2f s so far)", motion_start_s,
                      plant.slipped_s());
        say(text);
        session.start_held();
      }
    }
    // The square.
    if (c.square_side_m > 0 && moving && square_pid < 0 && square_status < 0) {
      square_pid =
          spawn_logged({drive_square, "--lcm-url", lcm_url, "--side", std::to_string(c.square_side_m), "--loops",
                        std::to_string(c.square_loops), "--start",
                        std::to_string(start.x) + "," + std::to_string(start.y) + "," + std::to_string(start.theta)},
                       (out / "programs" / "drive_square.log").string());
      if (square_pid < 0) throw std::runtime_error("cannot run " + drive_square);
      say("drive_square: a " + std::to_string(c.square_side_m) + " m square, " + std::to_string(c.square_loops) +
          " loop(s)");
    }
    if (square_pid > 0 && waitpid(square_pid, &square_status, WNOHANG) == square_pid) square_pid = -1;
    if (recorder.exploration_done_us > 0 && wall_us() - recorder.exploration_done_us > 2'000'000) {
      end_reason = "exploration ended";
      break;
    }
    if (wall_elapsed_s() >= c.duration_s) break;
  }
  say("ending: " + end_reason);
  session.stop();
  if (square_pid > 0) {
    kill(square_pid, SIGTERM);
    waitpid(square_pid, &square_status, 0);
  }
  plant.join();
  std::string board_done;
  for (const std::string& line : board.stop(10.0)) {
    if (line.rfind("done ", 0) == 0) board_done = line;
  }
  std::string hub_done;
  for (const std::string& line : hub.stop(3.0)) {
    if (line.rfind("done ", 0) == 0) hub_done = line;
  }
  recorder.log->flush();
  const double wall_s = wall_elapsed_s();

  // The report.
  const std::vector<StampedPose2> truth_samples = truth.samples();
  const tw::PoseErrors slam_errors = tw::pose_errors(recorder.slam_poses, truth_samples);
  const tw::PoseErrors odometry_errors = tw::pose_errors(recorder.odometry, truth_samples, start);
  const auto board_kv = key_values(board_done);
  const double emulated_s = number_or(board_kv, "emulated_s", plant.emulated_s());
  const double board_wall_s = number_or(board_kv, "wall_s", plant.board_wall_s());
  nlohmann::json report;
  report["world"] = c.world;
  report["config"] = c.config_path.empty() ? "(defaults)" : c.config_path;
  report["start"] = {start.x, start.y, start.theta};
  report["seed"] = c.seed;
  report["noise"] = c.noise;
  report["end_reason"] = end_reason;
  report["ok"] = ok;
  report["wall_time_s"] = wall_s;
  report["emulated_time_s"] = emulated_s;
  report["real_time_factor"] = board_wall_s > 0 ? emulated_s / board_wall_s : 0.0;
  report["board_max_lag_ms"] = number_or(board_kv, "max_lag_ms", -1);
  report["board"] = board_done;
  report["hub"] = hub_done;
  report["truth_samples"] = truth_samples.size();
  if (!truth_samples.empty()) {
    const Pose2& last = truth_samples.back().pose;
    report["final_true_pose"] = {last.x, last.y, last.theta};
    report["final_distance_to_start_m"] = botlab::distance(last, start);
  }
  report["board_slipped_s"] = number_or(board_kv, "slipped_s", -1);
  report["motion_start_s"] = motion_start_s;
  // A stall of the emulation while the robot moves jumps the board's clock at the next time sync
  // (gyro rates integrated over the jump, odometry out of step with the lidar): runs that slipped
  // more than 0.5 s after motion began measure the machine's load more than the robot.
  const double slipped_moving_s =
      motion_start_s >= 0 ? number_or(board_kv, "slipped_s", plant.slipped_s()) - slipped_at_motion_s : 0.0;
  report["board_slipped_while_moving_s"] = slipped_moving_s;
  report["timing_ok"] = slipped_moving_s <= 0.5;
  report["board_time_synced"] = number_or(board_kv, "time_synced", -1) == 1;
  report["board_command_timeouts"] = number_or(board_kv, "command_timeouts", -1);
  report["driven_m"] = number_or(board_kv, "path_m", -1);
  report["slam_pose_vs_truth"] = to_json(slam_errors);
  report["odometry_vs_truth"] = to_json(odometry_errors);
  const double lidar_span_s = 1e-6 * static_cast<double>(recorder.last_lidar_us - recorder.first_lidar_us);
  report["lidar"] = {
      {"scans", recorder.lidar_scans},
      {"scan_rate_hz", recorder.lidar_scans > 1 ? static_cast<double>(recorder.lidar_scans - 1) / lidar_span_s : 0.0},
      {"emulator_unplugs", lidar.unplugs()},
      {"emulator_overflow_bytes", lidar.overflow_bytes()}};
  const std::vector<double>& lags = session.status().slam_lags_s();
  report["slam_lag_ms"] = {{"poses_matched", lags.size()},
                           {"p50", lags.empty() ? 0.0 : 1000.0 * *botlab::percentile(lags, 0.5)},
                           {"p90", lags.empty() ? 0.0 : 1000.0 * *botlab::percentile(lags, 0.9)}};
  nlohmann::json programs = nlohmann::json::array();
  for (const auto& p : session.supervisor().programs()) {
    programs.push_back(
        {{"name", p.spec.name}, {"starts", p.starts}, {"state", rb::to_string(p.state)}, {"last_exit", p.last_exit}});
  }
  report["programs"] = programs;
  if (recorder.exploration_state >= 0) {
    // exploration_status_t's STATE_* numbers: 0 initializing, 1 exploring, 2 returning home,
    // 3 completed, 4 failed.
    report["exploration_state"] =
        recorder.exploration_end_state >= 0 ? recorder.exploration_end_state : recorder.exploration_state;
    report["exploration_states"] = recorder.exploration_history;
  }
  std::string map_text = "no SLAM_MAP received";
  if (recorder.last_map) {
    std::string error;
    if (const auto grid = botlab::grid_from_message(*recorder.last_map, &error)) {
      const tw::MapMeasures m = tw::map_measures(*grid, world);
      report["map"] = {{"vs_world", to_json(m.agreement)},
                       {"vs_world_aligned", to_json(m.aligned.agreement)},
                       {"alignment", {m.aligned.a_to_b.x, m.aligned.a_to_b.y, m.aligned.a_to_b.theta}},
                       {"world_free_known_fraction", m.world_free_known_fraction}};
      botlab::write_map_file(*grid, (out / "map.map").string());
      botlab::write_png(botlab::render_grid(*grid), (out / "map.png").string());
      char text[160];
      std::snprintf(text, sizeof text,
                    "map agreement %.1f%% (%llu cells known in both), %.1f%% of the world's free cells known",
                    100.0 * m.agreement.agreement(), static_cast<unsigned long long>(m.agreement.known_in_both),
                    100.0 * m.world_free_known_fraction);
      map_text = text;
    } else {
      map_text = "bad SLAM_MAP: " + error;
    }
  }
  std::ofstream(out / "report.json") << report.dump(2) << "\n";
  char summary[512];
  std::snprintf(
      summary, sizeof summary,
      "%.1f s wall, %.1f s emulated (%.2f x real time); %s; SLAM_POSE vs truth rms %.3f m / %.3f rad "
      "(max %.3f m, %zu poses); odometry rms %.3f m; lidar %.2f Hz; wrote %s/{twin.log,map.map,map.png,report.json}",
      wall_s, emulated_s, board_wall_s > 0 ? emulated_s / board_wall_s : 0.0, map_text.c_str(),
      slam_errors.rms_position_m, slam_errors.rms_heading_rad, slam_errors.max_position_m, slam_errors.compared,
      odometry_errors.rms_position_m, report["lidar"]["scan_rate_hz"].get<double>(), out.string().c_str());
  say(summary);
  return ok ? 0 : 1;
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
