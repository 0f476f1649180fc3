// motion_controller: follows CONTROLLER_PATH with the rotate-translate-rotate controller.
// Default (fused, BotLab's method): ODOMETRY at 100 Hz moved into the map frame by SLAM_POSE
// (PathFollowerNode); until the first SLAM_POSE the odometry frame is the map frame, so a robot
// without SLAM drives on odometry. --pose-channel follows one pose channel instead
// (MotionControllerNode). Either node runs live through the node layer's LcmNodeAdapter.
#include <csignal>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/lcm_delivery.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/motion_controller_node.hpp"
#include "botlab/nodes/path_follower_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct ControllerProgramOptions {
  botlab::MotionControllerNodeOptions node;
  std::string lcm_url;
  std::string pose_channel;
};

void add_options(CLI::App& app, ControllerProgramOptions& p) {
  botlab::MotionControllerNodeOptions& o = p.node;
  app.set_config("--config", "", "TOML/INI file with any of these options; unknown keys are errors");
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--lcm-url", p.lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--pose-channel", p.pose_channel,
                 "Follow this one pose channel (ODOMETRY: odometry_t, or a pose_xyt_t channel such as "
                 "SLAM_POSE) instead of ODOMETRY moved into the map frame by SLAM_POSE");
  app.add_option("--kw", o.rtr.kw, "Turn gain [rad/s per rad]")->capture_default_str();
  app.add_option("--kd", o.rtr.kd, "Drive gain [m/s per m]")->capture_default_str();
  app.add_option("--distance-threshold", o.rtr.distance_threshold_m, "Waypoint reached within [m]")
      ->capture_default_str();
  app.add_option("--angle-threshold", o.rtr.angle_threshold_rad, "Turn done within [rad]")->capture_default_str();
  app.add_option("--reorient-threshold", o.rtr.reorient_threshold_rad,
                 "Turn again beyond this bearing error while driving [rad]")
      ->capture_default_str();
  app.add_flag("--align-final-heading,!--no-align-final-heading", o.rtr.align_final_heading,
               "Turn to the last waypoint's heading")
      ->capture_default_str();
  app.add_option("--max-v", o.rtr.limits.max_v_mps, "[m/s]")->capture_default_str();
  app.add_option("--max-w", o.rtr.limits.max_w_radps, "[rad/s]")->capture_default_str();
  app.add_option("--max-accel", o.rtr.limits.max_accel_mps2, "[m/s^2]")->capture_default_str();
  app.add_option("--max-angular-accel", o.rtr.limits.max_angular_accel_radps2, "[rad/s^2]")->capture_default_str();
}

// One of the two nodes; `controller_of` is the controller in charge now, `each_pass` runs after
// every wait, `summary` is the closing line.
struct ControllerWiring {
  std::unique_ptr<botlab::Node> node;
  std::function<const botlab::RtrController&()> controller_of;
  std::function<void()> each_pass = [] {};
  std::function<void()> summary;
};

// --pose-channel: MotionControllerNode on that one channel.
ControllerWiring wire_single_channel(botlab::MotionControllerNodeOptions o, const std::string& pose_channel) {
  ControllerWiring w;
  o.pose_channel = pose_channel;
  auto* single = new botlab::MotionControllerNode(o);
  w.node.reset(single);
  std::fprintf(stderr, "motion_controller: following %s with poses from %s\n", o.path_channel.c_str(),
               o.pose_channel.c_str());
  w.controller_of = [single]() -> const botlab::RtrController& { return single->controller(); };
  w.summary = [single] {
    const auto& s = single->stats();
    std::fprintf(stderr, "motion_controller: %llu poses, %llu paths (%llu rejected), %llu commands\n",
                 static_cast<unsigned long long>(s.poses), static_cast<unsigned long long>(s.paths),
                 static_cast<unsigned long long>(s.rejected_paths), static_cast<unsigned long long>(s.commands));
  };
  return w;
}

// The default: PathFollowerNode, ODOMETRY moved into the map frame by SLAM_POSE.
ControllerWiring wire_fused(const botlab::MotionControllerNodeOptions& o) {
  ControllerWiring w;
  const botlab::PathFollowerNodeOptions fused = botlab::standalone_path_follower_options(o.rtr);
  auto* follower = new botlab::PathFollowerNode(fused);
  w.node.reset(follower);
  std::fprintf(stderr, "motion_controller: following %s with %s moved into the map frame by %s\n",
               fused.path_channel.c_str(), fused.odometry_channel.c_str(), fused.map_pose_channel.c_str());
  w.controller_of = [follower]() -> const botlab::RtrController& { return follower->controller(); };
  w.each_pass = [follower, fused, corrected = false]() mutable {
    if (!corrected && follower->frame().has_correction()) {
      corrected = true;
      std::fprintf(stderr, "motion_controller: first %s: following in the map frame\n", fused.map_pose_channel.c_str());
    }
  };
  w.summary = [follower] {
    const botlab::PathFollowerCounters& s = follower->counters();
    std::fprintf(stderr, "motion_controller: %llu odometry, %llu map poses, %llu paths, %llu rejected, %llu commands\n",
                 static_cast<unsigned long long>(s.odometry), static_cast<unsigned long long>(s.map_poses),
                 static_cast<unsigned long long>(s.paths), static_cast<unsigned long long>(s.rejected),
                 static_cast<unsigned long long>(s.commands));
  };
  return w;
}

// Runs the node until SIGINT or SIGTERM, printing each change of the controller's RTR phase;
// throws when LCM fails.
void run_controller(lcm::LCM& lcm, ControllerWiring& w) {
  botlab::LcmNodeAdapter live(lcm, *w.node);
  botlab::RtrPhase shown = w.controller_of().phase();
  const bool ok = botlab::spin_lcm(
      lcm, [] { return g_stop != 0; },
      [&] {
        const botlab::RtrController& c = w.controller_of();
        if (c.phase() != shown) {
          shown = c.phase();
          std::fprintf(stderr, "motion_controller: %s (waypoint %zu of %zu)\n", botlab::to_string(shown),
                       c.target_index() + 1, c.num_waypoints());
        }
        w.each_pass();
      });
  w.summary();
  if (!ok) throw std::runtime_error("LCM handle failed");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"motion_controller: rotate-translate-rotate path following (CONTROLLER_PATH -> MBOT_MOTOR_COMMAND)"};
  ControllerProgramOptions options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);

  try {
    lcm::LCM lcm(options.lcm_url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + options.lcm_url + "'");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    ControllerWiring wiring = options.pose_channel.empty() ? wire_fused(options.node)
                                                           : wire_single_channel(options.node, options.pose_channel);
    run_controller(lcm, wiring);
    const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
    if (delivery.stream && !delivery.delivered)
      std::fprintf(stderr, "motion_controller: warning: %s\n", delivery.problem.c_str());
  } catch (const std::exception& e) {
    std::cerr << "motion_controller: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
