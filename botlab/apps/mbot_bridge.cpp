// mbot_bridge: relays between the MBot firmware on a serial device and LCM, surviving unplug
// and replug, and reports link statistics periodically. See botlab/bridge/README.md.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/bridge/bridge_node.hpp"
#include "botlab/bridge/device_discovery.hpp"
#include "botlab/bridge/serial_port.hpp"
#include "botlab/messages/lcm_delivery.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0 + 0.5));
}

struct BridgeProgramOptions {
  botlab::bridge::BridgeNodeOptions node;
  std::string lcm_url;
  double stats_period_s = 5.0;
  double timesync_period_s = 1.0;
  double reconnect_max_s = 2.0;
};

void add_options(CLI::App& app, BridgeProgramOptions& p) {
  botlab::bridge::BridgeNodeOptions& o = p.node;
  app.add_option("--device", o.link.device,
                 "Serial device, e.g. /dev/ttyACM0 (reopened after unplug). Default: /dev/mbot_lcm "
                 "if present, else the first tty of USB 2e8a:000b interface 2 (the board's data "
                 "port), else wait for /dev/mbot_lcm");
  app.add_option("--baud", o.link.baud, "Baud rate")->capture_default_str()->check([](const std::string& s) {
    try {
      return botlab::bridge::is_supported_baud(std::stoi(s)) ? std::string() : "unsupported baud rate " + s;
    } catch (const std::exception&) {
      return "not a baud rate: " + s;
    }
  });
  app.add_option("--lcm-url", p.lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--stats-period", p.stats_period_s, "Seconds between link statistics lines (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timesync-period", p.timesync_period_s,
                 "Seconds between the bridge's own time syncs (0: only relay MBOT_TIMESYNC)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--reconnect-max", p.reconnect_max_s, "Longest wait between attempts to reopen the device [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

// After parsing: the device (given, found, or the one to wait for) and the link's periods.
void resolve(BridgeProgramOptions& p) {
  botlab::bridge::BridgeNodeOptions& o = p.node;
  if (o.link.device.empty()) {
    if (const auto found = botlab::bridge::find_mbot_device()) {
      o.link.device = found->path.string();
      std::fprintf(stderr, "mbot_bridge: opening %s (%s)\n", o.link.device.c_str(), found->reason.c_str());
    } else {
      o.link.device = "/dev/mbot_lcm";
      std::fprintf(stderr,
                   "mbot_bridge: no MBot board found (no /dev/mbot_lcm, no tty of USB 2e8a:000b "
                   "interface 2); waiting for %s\n",
                   o.link.device.c_str());
    }
  } else {
    std::fprintf(stderr, "mbot_bridge: opening %s (--device)\n", o.link.device.c_str());
  }
  o.link.timesync_period = to_ms(p.timesync_period_s);
  o.link.reconnect_max = to_ms(p.reconnect_max_s);
}

// Relays until SIGINT or SIGTERM, a link statistics line every stats period; throws when LCM fails.
void relay(lcm::LCM& lcm, const BridgeProgramOptions& p) {
  botlab::bridge::BridgeNode node(
      lcm, p.node, [](const std::string& line) { std::fprintf(stderr, "mbot_bridge: %s\n", line.c_str()); });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  using Clock = std::chrono::steady_clock;
  const auto stats_period = to_ms(p.stats_period_s);
  auto last_report = Clock::now();
  botlab::bridge::LinkStats reported = node.link().stats();
  while (!g_stop) {
    if (!node.spin_once(std::chrono::milliseconds(200))) throw std::runtime_error("LCM failed");
    const auto now = Clock::now();
    if (stats_period.count() > 0 && now - last_report >= stats_period) {
      const double interval_s = std::chrono::duration<double>(now - last_report).count();
      std::fprintf(stderr, "mbot_bridge: %s\n",
                   botlab::bridge::format_link_stats(node.link().stats(), reported, interval_s, node.link().connected())
                       .c_str());
      reported = node.link().stats();
      last_report = now;
    }
  }
}

void run_bridge(const BridgeProgramOptions& p) {
  lcm::LCM lcm(p.lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + p.lcm_url + "'");
  relay(lcm, p);  // the node unsubscribes before the connection is finished below
  // What the board sent last must reach the others before the bridge is gone.
  const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
  if (delivery.stream && !delivery.delivered)
    std::fprintf(stderr, "mbot_bridge: warning: %s\n", delivery.problem.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mbot_bridge: MBot firmware serial link <-> LCM (MBOT_ENCODERS, MBOT_IMU, "
      "ODOMETRY, MBOT_STATUS out; MBOT_MOTOR_COMMAND, RESET_ODOMETRY, MBOT_TIMESYNC in)"};
  BridgeProgramOptions options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);
  resolve(options);

  try {
    run_bridge(options);
  } catch (const std::exception& e) {
    std::cerr << "mbot_bridge: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
