// rplidar_driver: a Slamtec RPLidar A1/A2 on a serial device -> lidar_t on LCM, one message per
// revolution; survives unplug/replug, stalls, garbage and health errors, and prints link
// statistics periodically. See botlab/drivers/rplidar/README.md.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/drivers/rplidar/lidar_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0 + 0.5));
}

using namespace botlab::rplidar;

struct DriverProgramOptions {
  LidarNodeOptions node;
  std::string lcm_url;
  double stats_period_s = 1.0;
  double stall_timeout_s = 1.0;
  double reconnect_max_s = 2.0;
  double duration_s = 0.0;
  int motor_pwm = node.driver.motor_pwm;
};

void add_options(CLI::App& app, DriverProgramOptions& p) {
  LidarNodeOptions& o = p.node;
  app.add_option("--device", o.driver.device, "Serial device, e.g. /dev/ttyUSB0 (reopened after unplug)")->required();
  app.add_option("--baud", o.driver.baud, "Baud rate: 115200 for the A1, 256000 for the A2")
      ->capture_default_str()
      ->check(CLI::Range(1, 4000000));
  const std::map<std::string, ScanMode> modes{{"standard", ScanMode::kStandard}, {"express", ScanMode::kExpress}};
  app.add_option("--mode", o.driver.mode, "Scan mode: standard (SCAN) or express (EXPRESS_SCAN)")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case))
      ->default_str("standard");
  const std::map<std::string, MotorControl> motors{{"auto", MotorControl::kAuto},
                                                   {"dtr", MotorControl::kDtr},
                                                   {"pwm", MotorControl::kPwm},
                                                   {"none", MotorControl::kNone}};
  app.add_option("--motor", o.driver.motor,
                 "Motor control: auto (ask the device), dtr (A1 adapter), pwm (SET_MOTOR_PWM, A2), none")
      ->transform(CLI::CheckedTransformer(motors, CLI::ignore_case))
      ->default_str("auto");
  app.add_option("--motor-pwm", p.motor_pwm, "Motor PWM duty for --motor pwm (1..1023)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1023));
  app.add_option("--lcm-url", p.lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--channel", o.channel, "LCM channel")->capture_default_str();
  app.add_option("--min-quality", o.driver.min_quality,
                 "Standard-scan returns of lower quality (0..63) are published as no return (0)")
      ->capture_default_str()
      ->check(CLI::Range(0, 63));
  app.add_option("--stats-period", p.stats_period_s, "Seconds between statistics lines (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stall-timeout", p.stall_timeout_s, "Seconds without a revolution before the scan is restarted")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--reconnect-max", p.reconnect_max_s, "Longest wait between attempts to reopen the device [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", p.duration_s, "Stop after this many seconds (0: run until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

// After parsing: the driver's settings from the command line's units.
void resolve(DriverProgramOptions& p) {
  p.node.driver.motor_pwm = static_cast<uint16_t>(p.motor_pwm);
  p.node.driver.stall_timeout = to_ms(p.stall_timeout_s);
  p.node.driver.reconnect_max = std::max(to_ms(p.reconnect_max_s), p.node.driver.reconnect_initial);
}

// Publishes until SIGINT, SIGTERM or --duration, a statistics line every stats period. Returns
// the exit status: 1 when the driver failed.
int run_driver(const DriverProgramOptions& p) {
  lcm::LCM lcm(p.lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + p.lcm_url + "'");
  LidarNode node(lcm, p.node,
                 [](const std::string& line) { std::fprintf(stderr, "rplidar_driver: %s\n", line.c_str()); });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto stats_period = to_ms(p.stats_period_s);
  auto last_report = start;
  DriverStats reported = node.driver().stats();
  while (!g_stop) {
    node.spin_once(std::chrono::milliseconds(100));
    if (node.driver().failed()) {
      std::fprintf(stderr, "rplidar_driver: error: %s\n", node.driver().failure().c_str());
      return 1;
    }
    const auto now = Clock::now();
    if (stats_period.count() > 0 && now - last_report >= stats_period) {
      const double interval_s = std::chrono::duration<double>(now - last_report).count();
      std::fprintf(
          stderr, "rplidar_driver: %s\n",
          format_driver_stats(node.driver().stats(), reported, node.take_latency(), interval_s, node.driver().state())
              .c_str());
      reported = node.driver().stats();
      last_report = now;
    }
    if (p.duration_s > 0 && now - start >= to_ms(p.duration_s)) break;
  }
  node.driver().shutdown();
  std::fprintf(stderr, "rplidar_driver: stopped after %llu revolutions\n",
               static_cast<unsigned long long>(node.published()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rplidar_driver: Slamtec RPLidar A1/A2 (serial) -> lidar_t on LCM, one per revolution"};
  DriverProgramOptions options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);
  resolve(options);

  try {
    return run_driver(options);
  } catch (const std::exception& e) {
    std::cerr << "rplidar_driver: error: " << e.what() << "\n";
    return 1;
  }
}
