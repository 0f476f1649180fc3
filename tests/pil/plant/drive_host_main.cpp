// mbot-pil-drive-host: the host program of the full-stack PIL scenario. Over LCM it waits for
// the robot's first ODOMETRY (the link is up), then drives a script of segments by publishing
// MBOT_MOTOR_COMMAND at --rate-hz, then commands a stop and keeps listening for --settle
// seconds. Every ODOMETRY it receives is printed on stdout as
//     odometry <utime_us> <x_m> <y_m> <theta_rad>      (floats exact: 9 significant digits)
// and the last line is `done commands=<n> odometry=<n>`. Before it exits it delivers what it
// published (finish_lcm_delivery: on tcpq:// it half-closes the connection and reads until the
// hub closes its side; a plain close with the hub's ODOMETRY unread would reset the connection
// and lose the commands still queued in the kernel). Exit status 0; 1 when no ODOMETRY arrives
// within --link-timeout seconds (wall clock; also a gap between two ODOMETRY messages during the
// drive), LCM fails, or the commands could not be delivered.
//
// --clock says what the segments' seconds are: `wall` (the host's clock, as any host program),
// or `odometry` (the robot's: ODOMETRY messages received since the drive began, at the
// firmware's --odometry-rate-hz). With the odometry clock the script takes the same robot time
// however fast the robot's side runs (an emulated firmware on a loaded machine, say).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/lcm_delivery.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Segment {
  double trans_v_mps = 0.0;
  double angular_v_radps = 0.0;
  double duration_s = 0.0;
};

// "v,w,seconds" -> Segment; an empty string when it parses, else the reason.
std::string parse_segment(const std::string& text, Segment& out) {
  std::istringstream in(text);
  char c1 = 0;
  char c2 = 0;
  if (!(in >> out.trans_v_mps >> c1 >> out.angular_v_radps >> c2 >> out.duration_s) || c1 != ',' || c2 != ',' ||
      !(in >> std::ws).eof() || out.duration_s <= 0.0) {
    return "segment must be v_mps,w_radps,seconds with seconds > 0: " + text;
  }
  return {};
}

class OdometryPrinter {
 public:
  void on_odometry(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::odometry_t* m) {
    std::printf("odometry %lld %.9g %.9g %.9g\n", static_cast<long long>(m->utime), m->x, m->y, m->theta);
    ++count;
    last_wall = Clock::now();
  }
  long count = 0;
  Clock::time_point last_wall;
};

int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mbot-pil-drive-host: drives a script of velocity segments over LCM "
      "(MBOT_MOTOR_COMMAND) and prints the ODOMETRY it receives"};
  std::string lcm_url;
  std::vector<std::string> segment_texts;
  double rate_hz = 20.0;
  double link_timeout_s = 30.0;
  double settle_s = 1.0;
  std::string clock_name = "wall";
  double odometry_rate_hz = 100.0;
  app.add_option("--lcm-url", lcm_url, "LCM URL, e.g. tcpq://127.0.0.1:PORT")->required();
  app.add_option("--segment", segment_texts, "v_mps,w_radps,seconds (repeat, in order)")->required();
  app.add_option("--rate-hz", rate_hz, "Command rate")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_option("--link-timeout", link_timeout_s, "Seconds to wait for the first ODOMETRY")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--settle", settle_s, "Seconds of stop commands and listening after the script")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--clock", clock_name, "What times the segments: wall or odometry")
      ->capture_default_str()
      ->check(CLI::IsMember({"wall", "odometry"}));
  app.add_option("--odometry-rate-hz", odometry_rate_hz, "The firmware's ODOMETRY rate")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  std::vector<Segment> segments(segment_texts.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string error = parse_segment(segment_texts[i], segments[i]);
    if (!error.empty()) {
      std::fprintf(stderr, "mbot-pil-drive-host: %s\n", error.c_str());
      return 2;
    }
  }
  if (settle_s > 0.0) segments.push_back({0.0, 0.0, settle_s});

  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::fprintf(stderr, "mbot-pil-drive-host: cannot open LCM at %s\n", lcm_url.c_str());
    return 1;
  }
  OdometryPrinter printer;
  lcm::Subscription* odometry = lcm.subscribe(botlab::channels::kOdometry, &OdometryPrinter::on_odometry, &printer);

  const auto deadline = Clock::now() + std::chrono::duration<double>(link_timeout_s);
  while (printer.count == 0) {
    if (Clock::now() > deadline) {
      std::fprintf(stderr, "mbot-pil-drive-host: no ODOMETRY within %.1f s\n", link_timeout_s);
      return 1;
    }
    if (lcm.handleTimeout(50) < 0) return 1;
  }

  // Seconds since the drive began, on the chosen clock.
  const auto drive_start = Clock::now();
  const long odometry_at_start = printer.count;
  const bool wall_clock = clock_name == "wall";
  auto clock_s = [&] {
    return wall_clock ? std::chrono::duration<double>(Clock::now() - drive_start).count()
                      : static_cast<double>(printer.count - odometry_at_start) / odometry_rate_hz;
  };
  const double period_s = 1.0 / rate_hz;
  long commands = 0;
  double segment_start_s = 0.0;
  double next_command_s = 0.0;
  for (const Segment& s : segments) {
    const double end_s = segment_start_s + s.duration_s;
    while (clock_s() < end_s) {
      if (Clock::now() - printer.last_wall > std::chrono::duration<double>(link_timeout_s)) {
        std::fprintf(stderr, "mbot-pil-drive-host: ODOMETRY stopped for %.1f s\n", link_timeout_s);
        return 1;
      }
      if (clock_s() >= next_command_s) {
        lcmtypes::mbot_motor_command_t cmd;
        cmd.utime = wall_utime();
        cmd.trans_v = static_cast<float>(s.trans_v_mps);
        cmd.angular_v = static_cast<float>(s.angular_v_radps);
        if (lcm.publish(botlab::channels::kMotorCommand, &cmd) != 0) return 1;
        ++commands;
        next_command_s += period_s;
      }
      // Wall clock: sleep (in LCM) until the next command is due; robot clock: until the next
      // ODOMETRY comes, which is what advances it.
      const double wait_s = wall_clock ? std::max(0.001, next_command_s - clock_s()) : 0.02;
      if (lcm.handleTimeout(static_cast<int>(std::ceil(wait_s * 1000.0))) < 0) return 1;
    }
    segment_start_s = end_s;
  }
  std::printf("done commands=%ld odometry=%ld\n", commands, printer.count);
  std::fflush(stdout);
  // Unsubscribed first: tcpq sends UNSUBSCRIBE when a subscription ends, which it cannot once
  // the connection is half-closed.
  lcm.unsubscribe(odometry);
  const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
  if (delivery.stream && !delivery.delivered) {
    std::fprintf(stderr, "mbot-pil-drive-host: the commands may not have been delivered: %s\n",
                 delivery.problem.c_str());
    return 1;
  }
  return 0;
}
