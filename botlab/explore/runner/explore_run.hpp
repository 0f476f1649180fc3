#pragma once
// `botlab explore`: the simulator, full SLAM from an empty map, the exploration node and the
// map-frame path follower in one process on the simulated clock, as fast as the CPU allows.
//
//   sim (LIDAR, ODOMETRY, MBOT_*, TRUE_POSE) -> SlamNode -> SLAM_POSE, SLAM_MAP
//   SLAM_POSE, SLAM_MAP -> ExplorationNode -> CONTROLLER_PATH, EXPLORATION_STATUS
//   ODOMETRY, SLAM_POSE, CONTROLLER_PATH -> PathFollowerNode -> MBOT_MOTOR_COMMAND -> sim
//
// The nodes are the ones the LCM programs run; here a MessageBus carries their messages
// synchronously, every message is written to the run log as it is published, and the motor
// commands reach the simulated firmware at its next 10 ms tick, as over the serial link. A run is
// a function of the world, the start, the seed and the options: the same inputs give the same
// log and the same report numbers (wall time apart).
//
// Bad input is refused before anything runs (InputError for the world file,
// std::invalid_argument otherwise): a world without free cells, a start outside the grid, a
// start whose footprint overlaps a wall (the message names the cell), a start not on free space
// with the footprint's clearance.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/control/rtr_controller.hpp"
#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/explore/coverage.hpp"
#include "botlab/explore/explorer.hpp"
#include "botlab/nodes/exploration_node.hpp"
#include "botlab/nodes/path_follower_node.hpp"
#include "botlab/nodes/slam_node.hpp"
#include "botlab/slam/slam_core.hpp"
#include "sim/lib/simulation.hpp"

namespace botlab::explore {

struct ExploreRunOptions {
  std::string world_path;
  std::optional<Pose2> start;  // default (0, 0, 0)
  uint64_t seed = 1;
  std::string out_dir;                 // run.log, map.map, map.png, report.json; empty: none written
  double max_sim_time_s = 1800.0;      // simulated time limit [s]
  double settle_after_finish_s = 1.0;  // simulated time run on after COMPLETED / FAILED
  bool log_particles = true;           // SLAM_PARTICLES in the run log (~14 kB per scan at 300 particles)
  bool slam_gyro = true;               // SLAM takes odometry's heading changes from MBOT_IMU's gyro
  sim::SimOptions sim;                 // seed and start pose are set from the fields above
  slam::SlamOptions slam;              // seed, initial pose and map placement are set by the run
  ExplorerOptions explorer;
  RtrOptions controller;                     // intermediate waypoints
  double final_distance_threshold_m = 0.01;  // the last waypoint of each path [m]
  // Speed shaping (issue 16): RtrOptions::shape_speed (through gentle waypoints, slower for the
  // heading error and the turn ahead) and the follower's clearance limit from SLAM_MAP
  // (PathFollowerNodeOptions::clearance_map_channel) and from the lidar's own returns
  // (PathFollowerNodeOptions::lidar_channel, ScanGuard). false: BotLab's RTR, stop and turn at
  // every waypoint.
  bool speed_shaping = true;
  double progress_period_s = 2.0;  // wall time between progress calls
};

// The defaults `botlab explore` uses: the simulator's (realistic noise), full SLAM with the
// lidar's per-ray times as logged (the simulator stamps each ray), heading changes from the gyro
// (without it realistic odometry left the 0.45 m maze's map rotated ~2 degrees), a map every
// 0.5 s, 300
// particles scoring every 2nd ray (the sensor model is ~70% of the run's CPU time; on the mazes
// this is 2.5x faster than 500 particles and every ray, with the same final pose error), the
// explorer's defaults, and the RTR controller with BotLab's 0.05 m waypoint tolerance but 0.01 m
// for each path's last waypoint (well inside the 0.05 m home tolerance, which the robot must
// meet with SLAM's error on top: on obstacle_slam, seeds 1-5, 0.02 m left it 0.012-0.051 m from
// home, 0.01 m 0.004-0.008 m) and gains kd = 1.5,
// kw = 2.5 (BotLab's 0.5 and 0.8 suit a 10 Hz pose; the follower runs at the 100 Hz odometry
// rate, and slow turns dominated the exploration time).
ExploreRunOptions default_run_options();

struct ExploreProgress {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  ExplorationState state = ExplorationState::kInitializing;
  std::size_t frontiers = 0;
  double explored_fraction = 0.0;
};

struct StateTime {
  ExplorationState state = ExplorationState::kInitializing;
  double time_s = 0.0;  // simulated time the state was entered [s]
};

struct ExploreReport {
  std::string world_path;
  Pose2 start;
  uint64_t seed = 0;
  ExplorationState final_state = ExplorationState::kInitializing;
  std::string failure_reason;  // empty unless FAILED (or the time limit)
  bool time_limit_reached = false;
  Coverage coverage;  // of the reachable free space of the true world
  // Reachable free cells on the true world's grid edge: the world is not closed (the simulator's
  // off-grid space is open, and the frontier there is never explored). 0 for a closed world.
  std::size_t open_edge_cells = 0;
  // A lower bound on the path any exploration must drive [m]: to see a cell the robot must come
  // within the lidar's range r of it (straight line) and end at home, so it drives at least
  // 2 max_c max(0, |c - start| - r) over the reachable cells c. Valid, and loose (it ignores
  // walls and every cell but the farthest); driven_m / this is reported, not a target.
  double coverage_lower_bound_m = 0.0;
  // The same with the free-space shortest path instead of the straight line (coverage.hpp,
  // coverage_lower_bounds): still valid, still one farthest cell, tighter in a building.
  double coverage_geodesic_lower_bound_m = 0.0;
  evaluation::MapAgreement agreement;  // final SLAM map vs the true world, on cells known in both
  // The same, leaving out the free cells of the true world that touch a wall (4-neighbour): the
  // wall faces, where the mapper's endpoint rule thickens walls (see README). A diagnostic.
  evaluation::MapAgreement agreement_off_wall_faces;
  double final_distance_to_home_m = 0.0;            // true final pose to the true start
  double final_estimated_distance_to_home_m = 0.0;  // SLAM's final pose to home
  double final_slam_error_m = 0.0;                  // SLAM's final pose to the truth
  uint64_t collisions = 0;
  uint64_t contact_steps = 0;
  // Where and when each collision began (the simulator's CollisionEvent), with SLAM's last pose
  // then (its error shows whether the robot was lost or the plan ran too close).
  struct CollisionRecord {
    double time_s = 0.0;
    Pose2 true_pose;
    std::optional<Pose2> slam_pose;
  };
  std::vector<CollisionRecord> collision_events;
  double sim_time_s = 0.0;
  // Measured, not inputs (excluded from determinism): the wall time of the simulation loop, and
  // of the set-up before it (reading the world, building the nodes).
  double wall_time_s = 0.0;
  double setup_wall_time_s = 0.0;
  double driven_m = 0.0;  // true path length
  std::vector<StateTime> states;
  ExplorerCounters explorer;
  std::vector<TargetBlacklist::Entry> blacklist;
  std::size_t frontiers_left = 0;
  std::size_t unreachable_frontiers_left = 0;
  uint64_t scans_processed = 0;
  uint64_t paths_followed = 0;
  uint64_t log_messages = 0;
  // Measured, not inputs (excluded from determinism): every map update's stage times and what
  // it found (Explorer::cycles()), and SLAM's wall time per scan [ms].
  std::vector<ExplorerCycle> cycles;
  std::vector<double> slam_scan_ms;

  double speedup() const { return wall_time_s > 0.0 ? sim_time_s / wall_time_s : 0.0; }
};

// What a run leaves besides the report, for pictures and tests.
struct ExploreRunArtifacts {
  OccupancyGrid world;
  OccupancyGrid map;                // the final SLAM map
  std::vector<Point2> true_path;    // TRUE_POSE every 0.1 s
  std::vector<Point2> slam_path;    // SLAM_POSE
  std::vector<Frontier> frontiers;  // the explorer's last frontiers
  std::vector<Point2> targets;      // the frontier targets the explorer chose, in order
};

using ProgressFn = std::function<void(const ExploreProgress&)>;

// The settings of the three nodes a run builds (the SLAM map placed over the true world `truth`,
// SLAM started at the start pose with the run's seed), so that the same nodes can be built
// elsewhere (the tests that run them live against a run's log).
struct ExploreRunNodeOptions {
  SlamNodeOptions slam_node;
  slam::SlamOptions slam;
  ExplorationNodeOptions exploration;
  ExplorerOptions explorer;
  PathFollowerNodeOptions follower;
};
ExploreRunNodeOptions run_node_options(const ExploreRunOptions& options, const OccupancyGrid& truth);

// Checks the world and the start (see above); returns the true world's grid.
OccupancyGrid check_run_inputs(const ExploreRunOptions& options, const sim::World& world);

// Runs to COMPLETED / FAILED (then settle_after_finish_s more) or the time limit, and writes
// the outputs when out_dir is set (the directory is created). Throws for bad input (above) and
// for outputs that cannot be written.
ExploreReport run_exploration(const ExploreRunOptions& options, const ProgressFn& progress = {},
                              ExploreRunArtifacts* artifacts = nullptr);

}  // namespace botlab::explore
