// `botlab explore` runs the simulator, full SLAM, the
// exploration node and motion control together in one process on simulated time
// (botlab/explore/runner/explore_run.hpp) and writes run.log, map.map, map.png and report.json.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "botlab/apps/botlab_commands.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/explore/runner/explore_run.hpp"
#include "botlab/explore/runner/run_outputs.hpp"
#include "sim/lib/noise_presets.hpp"

namespace {

namespace ex = botlab::explore;

struct ExploreCli {
  ex::ExploreRunOptions run = ex::default_run_options();
  std::vector<double> start;
  std::string noise = "realistic";
  int particles = 0;
  bool quiet = false;
};

void add_explore_options(CLI::App& cmd, ExploreCli& c) {
  cmd.set_config("--config", "", "Read options from a TOML/INI file (keys = long option names)");
  cmd.allow_config_extras(CLI::config_extras_mode::error);
  cmd.add_option("--world", c.run.world_path, "World: a BotLab .map (log-odds > 0 are walls)")->required();
  cmd.add_option("--start", c.start, "Start pose x,y,theta [m, m, rad] (default 0,0,0)")->delimiter(',')->expected(3);
  cmd.add_option("--seed", c.run.seed, "Seed of the simulator's noise and of SLAM")->capture_default_str();
  cmd.add_option("--out", c.run.out_dir, "Write run.log, map.map, map.png and report.json here");
  cmd.add_option("--max-time", c.run.max_sim_time_s, "Simulated time limit [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--noise", c.noise, "Simulator noise preset: realistic or ideal")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  cmd.add_option("--num-particles", c.particles, "SLAM particles (default 300)")->check(CLI::Range(1, 200000));
  cmd.add_flag("--gyro,!--no-gyro", c.run.slam_gyro, "SLAM takes heading changes from the gyro (MBOT_IMU)")
      ->capture_default_str();
  cmd.add_option("--slam-field-every-scan", c.run.slam.field_follows_every_scan,
                 "SLAM's likelihood field follows every scan's map changes (true/false)")
      ->capture_default_str();
  cmd.add_option("--ray-stride", c.run.slam.sensor.ray_stride, "SLAM scores every n-th ray")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_flag("!--no-particles", c.run.log_particles, "Leave SLAM_PARTICLES out of run.log (the largest channel)");
  cmd.add_option("--robot-radius", c.run.explorer.planner.robot_radius_m, "Planning clearance radius [m]")
      ->capture_default_str();
  cmd.add_option("--min-frontier-length", c.run.explorer.frontiers.min_length_m,
                 "Frontiers shorter than this are ignored [m]")
      ->capture_default_str();
  cmd.add_option("--home-tolerance", c.run.explorer.home_tolerance_m, "Home is reached within this [m]")
      ->capture_default_str();
  cmd.add_option("--kw", c.run.controller.kw, "RTR turn gain [rad/s per rad]")->capture_default_str();
  cmd.add_option("--kd", c.run.controller.kd, "RTR drive gain [m/s per m]")->capture_default_str();
  cmd.add_option("--max-v", c.run.controller.limits.max_v_mps, "Speed limit [m/s]")->capture_default_str();
  cmd.add_option("--max-w", c.run.controller.limits.max_w_radps, "Turn rate limit [rad/s]")->capture_default_str();
  cmd.add_flag(
      "!--no-tour", c.run.explorer.tour.enabled,
      "Next frontier by score (nearest by path, longer ones worth a detour) instead of a tour (before issue 16)");
  cmd.add_option("--tour-replan-period", c.run.explorer.tour.replan_period_s,
                 "While driving, plan the frontier tour again this often [s]")
      ->capture_default_str();
  cmd.add_option("--tour-horizon", c.run.explorer.tour.horizon_m,
                 "Settle the path cost field this far [m] before planning the tour, further only when the tour "
                 "starts beyond it (0: the whole field)")
      ->capture_default_str();
  cmd.add_option("--unreachable-flood-cells", c.run.explorer.tour.unreachable_flood_cells,
                 "A tour's far first stop is first tested for reachability by a flood of at most this many cells "
                 "(0: settle the field out to it instead)")
      ->capture_default_str();
  cmd.add_option("--field-path-min", c.run.explorer.field_path_min_m,
                 "Targets at least this far by path cost [m] take the settled field's path instead of an A* search")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_flag("!--keep-seen-frontiers", c.run.explorer.give_up_seen_frontier_cells,
               "Do not give up frontier cells a reached target saw and could not resolve (before issue 16)");
  cmd.add_option("--home-fallback-radius", c.run.explorer.home_fallback_radius_m,
                 "Home plans failing at --robot-radius are tried at this clearance [m] (0: off)")
      ->capture_default_str();
  cmd.add_flag("!--no-speed-shaping", c.run.speed_shaping,
               "BotLab's RTR: stop and turn at every waypoint, no speed from the clearance (before issue 16)");
  cmd.add_flag("!--full-recompute", c.run.explorer.incremental_updates,
               "Recompute holes, distance grid and frontiers over the whole map on every map (before issue 16)");
  cmd.add_flag("--quiet", c.quiet, "No progress line and no summary");
}

int run_explore(ExploreCli& c) {
  if (!c.start.empty()) c.run.start = botlab::Pose2{c.start[0], c.start[1], c.start[2]};
  botlab::sim::apply_noise_preset(*botlab::sim::parse_noise_preset(c.noise), c.run.sim);
  if (c.particles > 0) c.run.slam.filter.num_particles = c.particles;
  ex::ProgressFn progress;
  if (!c.quiet) {
    progress = [](const ex::ExploreProgress& p) {
      std::fprintf(stderr, "botlab explore: %.1f s simulated (%.0fx real time), %s, %zu frontiers, explored %.1f%%\n",
                   p.sim_time_s, p.wall_time_s > 0 ? p.sim_time_s / p.wall_time_s : 0.0, ex::to_string(p.state),
                   p.frontiers, 100.0 * p.explored_fraction);
    };
  }
  const ex::ExploreReport r = ex::run_exploration(c.run, progress);
  if (!c.quiet) {
    std::fprintf(stderr,
                 "botlab explore: %s%s%s after %.1f s simulated in %.1f s wall (%.0fx real time)\n"
                 "  explored %.1f%% of %zu reachable free cells, map agreement %.1f%%, home %.3f m away "
                 "(SLAM says %.3f m), %llu collisions, %.1f m driven\n",
                 ex::to_string(r.final_state), r.failure_reason.empty() ? "" : ": ", r.failure_reason.c_str(),
                 r.sim_time_s, r.wall_time_s, r.speedup(), 100.0 * r.coverage.fraction(), r.coverage.reachable_cells,
                 100.0 * r.agreement.agreement(), r.final_distance_to_home_m, r.final_estimated_distance_to_home_m,
                 static_cast<unsigned long long>(r.collisions), r.driven_m);
    if (r.open_edge_cells > 0) {
      std::fprintf(stderr,
                   "  warning: the world is not closed: %zu reachable free cells lie on its grid's edge (the space "
                   "beyond is open to the simulator and can never be explored; close the world with walls)\n",
                   r.open_edge_cells);
    }
    if (!c.run.out_dir.empty()) {
      std::fprintf(stderr, "  wrote %s/{run.log,map.map,map.png,report.json}\n", c.run.out_dir.c_str());
    }
  }
  return r.final_state == ex::ExplorationState::kCompleted && !r.time_limit_reached ? 0 : 2;
}

}  // namespace

std::function<int()> botlab::cli::add_explore_command(CLI::App& app) {
  auto explore = std::make_shared<ExploreCli>();
  CLI::App* cmd =
      app.add_subcommand("explore",
                         "Explore a world: simulator + full SLAM + frontier exploration + RTR motion control in one "
                         "process on simulated time. Exit 0 when exploration completed and the robot is home, 2 when "
                         "it failed or ran out of time, 1 for bad input");
  add_explore_options(*cmd, *explore);
  return [explore, cmd]() -> int {
    if (!cmd->parsed()) return -1;
    try {
      return run_explore(*explore);
    } catch (const std::exception& e) {
      std::cerr << "botlab explore: error: " << e.what() << "\n";
      return 1;
    }
  };
}
