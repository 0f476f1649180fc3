// drive_square: sends the motion controller a square path and waits for its acknowledgement.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/common/pose2.hpp"
#include "botlab/messages/channels.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/robot_path_t.hpp"

namespace {
// LCM 1.3 subscribes member functions only.
struct ConfirmWaiter {
  int64_t path_utime;
  bool confirmed = false;
  void on_confirm(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::message_received_t* m) {
    if (m->creation_time == path_utime && m->channel == botlab::channels::kControllerPath) confirmed = true;
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drive_square: publish a square path on CONTROLLER_PATH (counter-clockwise from the start pose)"};
  std::string lcm_url;
  double side_m = 1.0;
  int loops = 1;
  std::vector<double> start = {0, 0, 0};
  double timeout_s = 5.0;
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: LCM's own default)");
  app.add_option("--side", side_m, "Side length [m]")->capture_default_str()->check(CLI::Range(0.05, 20.0));
  app.add_option("--loops", loops, "Times around")->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--start", start, "Start pose x,y,theta (the square's first corner and heading)")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--timeout", timeout_s, "Seconds to wait for MSG_CONFIRM, resending each second")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const botlab::Pose2 origin{start[0], start[1], start[2]};
  lcmtypes::robot_path_t path;
  path.utime =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  const botlab::Pose2 corners[4] = {
      {side_m, 0, botlab::kPi / 2}, {side_m, side_m, botlab::kPi}, {0, side_m, -botlab::kPi / 2}, {0, 0, 0}};
  for (int loop = 0; loop < loops; ++loop) {
    for (const auto& c : corners) {
      const botlab::Pose2 p = origin.compose(c);
      lcmtypes::pose_xyt_t w;
      w.utime = path.utime;
      w.x = static_cast<float>(p.x);
      w.y = static_cast<float>(p.y);
      w.theta = static_cast<float>(p.theta);
      path.path.push_back(w);
    }
  }
  path.path_length = static_cast<int32_t>(path.path.size());

  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "drive_square: error: cannot open LCM at '" << lcm_url << "'\n";
    return 1;
  }
  ConfirmWaiter waiter{path.utime};
  lcm.subscribe(botlab::channels::kMessageConfirm, &ConfirmWaiter::on_confirm, &waiter);
  bool& confirmed = waiter.confirmed;
  for (int attempt = 0; attempt < std::max(1, static_cast<int>(std::ceil(timeout_s))) && !confirmed; ++attempt) {
    lcm.publish(botlab::channels::kControllerPath, &path);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (!confirmed && std::chrono::steady_clock::now() < until) lcm.handleTimeout(100);
  }
  std::printf("drive_square: sent %d waypoints (%d x %.2f m square)%s\n", path.path_length, loops, side_m,
              confirmed ? ", acknowledged" : "");
  if (!confirmed) {
    std::cerr << "drive_square: no acknowledgement on " << botlab::channels::kMessageConfirm << " within " << timeout_s
              << " s (is motion_controller running?)\n";
    return 2;
  }
  return 0;
}
