// exploration: the frontier-exploration node on a live LCM (SLAM_MAP, SLAM_POSE in;
// CONTROLLER_PATH, EXPLORATION_STATUS out). Run it beside `slam --lcm-url` and
// `motion_controller --pose-channel SLAM_POSE`; it exits 0 once exploration has completed
// (robot home), 2 when it failed (the reason is printed).
#include <csignal>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/lcm_delivery.hpp"
#include "botlab/nodes/exploration_node.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exploration: frontier exploration (SLAM_MAP, SLAM_POSE -> CONTROLLER_PATH, EXPLORATION_STATUS)"};
  botlab::ExplorationNodeOptions node;
  botlab::explore::ExplorerOptions ex;
  std::string lcm_url;
  app.set_config("--config", "", "TOML/INI file with any of these options; unknown keys are errors");
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--team-number", node.team_number, "exploration_status_t.team_number")->capture_default_str();
  app.add_option("--pose-channel", node.pose_channel, "Robot pose in the map frame")->capture_default_str();
  app.add_option("--map-channel", node.map_channel, "Occupancy grid")->capture_default_str();
  app.add_option("--path-channel", node.path_channel, "Paths for the motion controller")->capture_default_str();
  app.add_option("--status-channel", node.status_channel, "Exploration status")->capture_default_str();
  app.add_option("--robot-radius", ex.planner.robot_radius_m, "Planning clearance radius [m]")->capture_default_str();
  app.add_option("--min-frontier-length", ex.frontiers.min_length_m, "Frontiers shorter than this are ignored [m]")
      ->capture_default_str();
  app.add_option("--home-tolerance", ex.home_tolerance_m, "Home is reached within this [m]")->capture_default_str();
  app.add_option("--max-time", ex.max_time_s, "Fail after exploring this long [s] (0: no limit)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
    botlab::ExplorationNode exploration(node, ex);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "exploration: waiting for %s and %s\n", node.map_channel.c_str(), node.pose_channel.c_str());
    const botlab::explore::Explorer& explorer = exploration.explorer();
    {
      botlab::LcmNodeAdapter live(lcm, exploration);
      auto shown = explorer.state();
      // Until stopped, LCM fails (as before: the summary follows) or exploration has finished.
      botlab::spin_lcm(
          lcm, [&] { return g_stop != 0 || explorer.finished(); },
          [&] {
            if (explorer.state() != shown) {
              shown = explorer.state();
              std::fprintf(stderr, "exploration: %s%s%s\n", botlab::explore::to_string(shown),
                           explorer.status().failure_reason.empty() ? "" : ": ",
                           explorer.status().failure_reason.c_str());
            }
          });
    }
    const auto& c = explorer.status().counters;
    std::fprintf(stderr, "exploration: %llu maps, %llu poses, %llu paths, %zu targets blacklisted\n",
                 static_cast<unsigned long long>(c.map_updates), static_cast<unsigned long long>(c.pose_updates),
                 static_cast<unsigned long long>(c.paths_sent), explorer.blacklist().entries().size());
    // The last status (COMPLETED or FAILED) must reach the others before this program is gone.
    const botlab::LcmDelivery delivery = botlab::finish_lcm_delivery(lcm);
    if (delivery.stream && !delivery.delivered)
      std::fprintf(stderr, "exploration: warning: %s\n", delivery.problem.c_str());
    if (explorer.state() == botlab::explore::ExplorationState::kFailed) return 2;
  } catch (const std::exception& e) {
    std::cerr << "exploration: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
