// rplidar_emulator: an emulated Slamtec RPLidar A1/A2 on a pseudo-terminal, its scans cast by the
// simulator's lidar model in a world, with injectable faults. See sim/rplidar/README.md.
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "botlab/messages/log_file.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "sim/rplidar/emulator_runner.hpp"
#include "sim/rplidar/pose_track.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

using botlab::sim::rplidar::SentRay;

// The rays the emulator sent, one lidar_t per (mode, revolution), in the driver's convention.
class TruthLog {
 public:
  TruthLog(const std::string& path, std::string channel) : writer_(path), channel_(std::move(channel)) {}
  ~TruthLog() { flush_revolution(); }
  void add(const SentRay& r) {
    if (!msg_.ranges.empty() && (r.express != express_ || r.revolution != revolution_)) flush_revolution();
    express_ = r.express;
    revolution_ = r.revolution;
    if (msg_.ranges.empty()) msg_.utime = r.utime;
    msg_.ranges.push_back(static_cast<float>(r.range_m));
    msg_.thetas.push_back(static_cast<float>(r.theta_rad));
    msg_.times.push_back(r.utime);
    msg_.intensities.push_back(static_cast<float>(r.intensity));
  }

 private:
  void flush_revolution() {
    if (msg_.ranges.empty()) return;
    msg_.num_ranges = static_cast<int32_t>(msg_.ranges.size());
    writer_.write_message(msg_.times.back(), channel_, msg_);
    writer_.flush();
    msg_ = lcmtypes::lidar_t{};
  }
  botlab::LogWriter writer_;
  std::string channel_;
  lcmtypes::lidar_t msg_{};
  bool express_ = false;
  int64_t revolution_ = -1;
};

namespace emu = botlab::sim::rplidar;

void log_line(const std::string& line) { std::fprintf(stderr, "rplidar_emulator: %s\n", line.c_str()); }

struct CommandLine {
  emu::EmulatorOptions o;
  std::string world_path;
  std::vector<double> pose{0.0, 0.0, 0.0};
  std::string trajectory_path;
  std::string link_path;
  std::string truth_log_path;
  std::string truth_channel = "LIDAR_TRUTH";
  std::vector<std::string> fault_specs;
  bool control_stdin = false;
  double duration_s = 0.0;
  int64_t latency_us = 1000;
};

// Where the lidar is and what it is: the world, its pose, the device model and its timing and noise.
void add_device_options(CLI::App& app, CommandLine& cl) {
  emu::EmulatorOptions& o = cl.o;
  app.add_option("--world", cl.world_path, "World: a BotLab .map file (occupied cells are walls)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--pose", cl.pose, "Lidar pose x,y,theta [m, m, rad] in the world")->delimiter(',')->expected(3);
  app.add_option("--trajectory", cl.trajectory_path,
                 "Poses over time instead: lines 't x y theta' (s since start, m, m, rad)")
      ->check(CLI::ExistingFile);
  const std::map<std::string, emu::DeviceModel> models{{"a1", emu::DeviceModel::kA1}, {"a2", emu::DeviceModel::kA2}};
  app.add_option("--model", o.model, "a1 (motor by DTR, no GET_ACC_BOARD_FLAG) or a2 (motor by SET_MOTOR_PWM)")
      ->transform(CLI::CheckedTransformer(models, CLI::ignore_case))
      ->default_str("a1");
  app.add_option("--baud", o.baud, "Wire time of each byte (10 bits) at this rate")
      ->capture_default_str()
      ->check(CLI::Range(1200, 4000000));
  app.add_option("--scan-rate", o.scan_rate_hz, "Head turns per second")->capture_default_str();
  app.add_option("--standard-sample-us", o.standard_sample_us, "Sample time in SCAN mode [us]")->capture_default_str();
  app.add_option("--express-sample-us", o.express_sample_us, "Sample time in EXPRESS_SCAN mode [us]")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the range noise, dropouts and garbage bytes")->capture_default_str();
  app.add_option("--range-noise-m", o.lidar.range_noise_std_m, "Range noise std [m]")->capture_default_str();
  app.add_option("--dropout", o.lidar.dropout_probability, "Per-ray probability of no return")->capture_default_str();
  app.add_option("--max-range-m", o.lidar.max_range_m, "Longest return [m] (at most 16)")->capture_default_str();
}

// The terminal's link, the faults, the truth log and how long and how the bytes are delivered.
void add_run_options(CLI::App& app, CommandLine& cl) {
  app.add_option("--link", cl.link_path,
                 "Keep a symlink here to the current terminal (a udev-style name that survives unplugs)");
  app.add_option("--fault", cl.fault_specs,
                 "T=FAULT: at T seconds after start, one of garbage:N, drop:N, stall:S, unplug:S, "
                 "health:good|warning|error[:CODE[:sticky]], dtr:0|1 (repeatable)");
  app.add_flag("--control-stdin", cl.control_stdin, "Read faults as commands, one per line, on standard input");
  app.add_option("--truth-log", cl.truth_log_path,
                 "Write every ray sent as lidar_t (one per revolution) to this LCM log");
  app.add_option("--truth-channel", cl.truth_channel, "Channel of the truth log")->capture_default_str();
  app.add_option("--duration", cl.duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--latency-us", cl.latency_us,
                 "Deliver bytes in bursts at most this often [us] (USB adapters deliver every 1-16 ms)")
      ->capture_default_str()
      ->check(CLI::Range(static_cast<int64_t>(100), static_cast<int64_t>(100000)));
}

// The --fault T=FAULT specs in time order (ties in the order given).
std::vector<std::pair<double, emu::Fault>> fault_schedule(const std::vector<std::string>& specs) {
  std::vector<std::pair<double, emu::Fault>> schedule;
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--fault '" + spec + "': expected T=FAULT");
    std::size_t used = 0;
    const double t = std::stod(spec.substr(0, eq), &used);
    if (used != eq || !(t >= 0)) throw std::invalid_argument("--fault '" + spec + "': T must be seconds >= 0");
    schedule.emplace_back(t, emu::parse_fault(spec.substr(eq + 1)));
  }
  std::stable_sort(schedule.begin(), schedule.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return schedule;
}

// Faults typed on standard input, one per line, applied as each line completes; a bad line is
// logged and ignored.
class StdinCommands {
 public:
  explicit StdinCommands(bool open) : open_(open) {}
  bool open() const { return open_; }

  // Reads what standard input has and applies its complete lines.
  void read_and_apply(emu::EmulatorRunner& runner) {
    char buf[256];
    const ssize_t n = read(0, buf, sizeof buf);
    if (n <= 0) {
      open_ = false;
      return;
    }
    pending_.append(buf, static_cast<size_t>(n));
    for (std::size_t nl; (nl = pending_.find('\n')) != std::string::npos;) {
      std::string cmd = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      while (!cmd.empty() && (cmd.back() == '\r' || cmd.back() == ' ')) cmd.pop_back();
      if (cmd.empty()) continue;
      try {
        runner.apply(emu::parse_fault(cmd), wall_us());
      } catch (const std::exception& e) {
        log_line(std::string("ignored command: ") + e.what());
      }
    }
  }

 private:
  bool open_;
  std::string pending_;
};

// Serves the terminal until a signal or --duration, applying the scheduled faults on time and
// stepping the device at most every latency_us (at once when a request arrives).
void serve(emu::EmulatorRunner& runner, const std::vector<std::pair<double, emu::Fault>>& schedule,
           const CommandLine& cl, int64_t start) {
  std::size_t next_fault = 0;
  StdinCommands commands(cl.control_stdin);
  int64_t next_wake = start;
  while (!g_stop) {
    const int64_t now = wall_us();
    if (cl.duration_s > 0 && now - start >= static_cast<int64_t>(cl.duration_s * 1e6)) break;
    while (next_fault < schedule.size() && now - start >= static_cast<int64_t>(schedule[next_fault].first * 1e6)) {
      runner.apply(schedule[next_fault].second, now);
      ++next_fault;
    }
    if (now >= next_wake) {
      runner.step(now);
      next_wake = std::max(runner.next_step_time(), now + cl.latency_us);
    }
    pollfd fds[2] = {{runner.fd(), POLLIN, 0}, {commands.open() ? 0 : -1, POLLIN, 0}};
    const int64_t wait_us = std::clamp<int64_t>(next_wake - wall_us(), 0, 50'000);
    timespec ts{static_cast<time_t>(wait_us / 1'000'000), static_cast<long>((wait_us % 1'000'000) * 1000)};
    if (ppoll(fds, 2, &ts, nullptr) > 0) {
      if (fds[0].revents & POLLIN) next_wake = 0;  // a request: answer it now
      if (commands.open() && (fds[1].revents & (POLLIN | POLLHUP))) commands.read_and_apply(runner);
    }
  }
}

std::string describe_stats(const emu::EmulatorRunner& runner) {
  const auto& s = runner.device().stats();
  return "stopped: " + std::to_string(s.nodes_sent) + " nodes, " + std::to_string(s.capsules_sent) + " capsules, " +
         std::to_string(s.bytes_sent) + " B sent, " + std::to_string(s.requests) + " requests (" +
         std::to_string(s.ignored_requests) + " ignored), garbage " + std::to_string(s.garbage_bytes) + " B, dropped " +
         std::to_string(s.dropped_bytes) + " B, stalled samples " + std::to_string(s.stalled_samples) + ", resets " +
         std::to_string(s.resets) + ", unplugs " + std::to_string(runner.unplugs()) + ", overflow " +
         std::to_string(runner.overflow_bytes()) + " B";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rplidar_emulator: an emulated Slamtec RPLidar A1/A2 on a pseudo-terminal, "
      "its scans cast by the simulator's lidar model in a world"};
  CommandLine cl;
  cl.o.lidar.max_range_m = 12.0;
  add_device_options(app, cl);
  add_run_options(app, cl);
  CLI11_PARSE(app, argc, argv);

  try {
    const emu::EmulatorOptions& o = cl.o;
    const std::vector<std::pair<double, emu::Fault>> schedule = fault_schedule(cl.fault_specs);
    const auto world = botlab::sim::World::from_map_file(cl.world_path);
    const emu::PoseTrack track = cl.trajectory_path.empty() ? emu::PoseTrack({cl.pose[0], cl.pose[1], cl.pose[2]})
                                                            : emu::PoseTrack::from_file(cl.trajectory_path);
    const int64_t start = wall_us();
    emu::EmulatorRunner runner(
        o, world, [&](botlab::TimestampUs t) { return track.at(static_cast<double>(t - start) * 1e-6); }, cl.link_path,
        [&](const std::string& line) {
          log_line(line);
          if (line.rfind("device ", 0) == 0) {
            std::printf("%s\n", line.c_str());  // for scripts: "device /dev/pts/N ..."
            std::fflush(stdout);
          }
        },
        start);
    std::unique_ptr<TruthLog> truth;
    if (!cl.truth_log_path.empty()) {
      truth = std::make_unique<TruthLog>(cl.truth_log_path, cl.truth_channel);
      runner.device().set_ray_observer([&](const emu::SentRay& r) { truth->add(r); });
    }
    log_line(std::string("model ") + (o.model == emu::DeviceModel::kA2 ? "A2" : "A1") + ", " + std::to_string(o.baud) +
             " baud, " + std::to_string(runner.device().rays_per_turn(false)) + " rays a turn (standard), " +
             std::to_string(runner.device().rays_per_turn(true)) + " (express), " + std::to_string(o.scan_rate_hz) +
             " Hz");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    serve(runner, schedule, cl, start);
    log_line(describe_stats(runner));
  } catch (const std::exception& e) {
    std::cerr << "rplidar_emulator: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
