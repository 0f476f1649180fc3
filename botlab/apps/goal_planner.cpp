// goal_planner: a goal pose (GOAL_POSE, pose_xyt_t; botlab-foxglove puts a Foxglove client's goal
// there) becomes a CONTROLLER_PATH, as botgui's click does: A* on the latest SLAM_MAP from the
// latest SLAM_POSE. GoalPlannerNode behind the node layer's LcmNodeAdapter.
#include <csignal>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/lcm_delivery.hpp"
#include "botlab/nodes/goal_planner_node.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"goal_planner: GOAL_POSE -> A* on SLAM_MAP from SLAM_POSE -> CONTROLLER_PATH"};
  botlab::GoalPlannerNodeOptions o;
  std::string lcm_url;
  app.set_config("--config", "", "TOML/INI file with any of these options; unknown keys are errors");
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: LCM's own default, udpm multicast)");
  app.add_option("--goal-channel", o.goal_channel, "Goal poses (pose_xyt_t)")->capture_default_str();
  app.add_option("--map-channel", o.map_channel, "Maps (occupancy_grid_t)")->capture_default_str();
  app.add_option("--pose-channel", o.pose_channel, "Robot poses (pose_xyt_t)")->capture_default_str();
  app.add_option("--path-channel", o.path_channel, "Paths out (robot_path_t)")->capture_default_str();
  app.add_option("--robot-radius", o.astar.robot_radius_m, "Clearance radius [m] (BotLab's 0.1)")
      ->capture_default_str();
  app.add_option("--obstacle-min-log-odds", o.distances.obstacle_min_log_odds,
                 "Cells with log-odds >= this are obstacles (0: occupied and unknown)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    botlab::GoalPlannerNode node(o);
    lcm::LCM lcm(lcm_url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    uint64_t goals_shown = 0;
    {
      botlab::LcmNodeAdapter live(lcm, node);
      std::fprintf(stderr, "goal_planner: %s -> %s (map %s, pose %s)\n", o.goal_channel.c_str(), o.path_channel.c_str(),
                   o.map_channel.c_str(), o.pose_channel.c_str());
      const bool ok = botlab::spin_lcm(
          lcm, [] { return g_stop != 0; },
          [&] {
            if (node.counters().goals != goals_shown) {
              goals_shown = node.counters().goals;
              std::fprintf(stderr, "goal_planner: %s\n", node.counters().last_status.c_str());
            }
          });
      const auto& c = node.counters();
      std::fprintf(stderr, "goal_planner: %llu goals, %llu paths, %llu not planned, %llu rejected messages\n",
                   static_cast<unsigned long long>(c.goals), static_cast<unsigned long long>(c.planned),
                   static_cast<unsigned long long>(c.not_planned), static_cast<unsigned long long>(c.rejected));
      if (!ok) throw std::runtime_error("LCM handle failed");
    }
    botlab::finish_lcm_delivery(lcm);
  } catch (const std::exception& e) {
    std::cerr << "goal_planner: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
