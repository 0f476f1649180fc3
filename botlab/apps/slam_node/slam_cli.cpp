#include "botlab/apps/slam_node/slam_cli.hpp"

#include <stdexcept>

#include "botlab/slam/world_model.hpp"

namespace botlab {

namespace {

// --config, the --grid-world preset, the input (--log or --lcm-url) and the mode.
void add_input_and_mode_options(CLI::App& app, SlamProgramOptions& o) {
  app.set_config("--config", "", "Read options from an INI/TOML file (keys are the long option names)");
  app.allow_config_extras(CLI::config_extras_mode::error);
  slam::SlamOptions& s = o.slam;
  // Defined first so that its callback runs before the options it presets: any of them given
  // explicitly on the same command line wins.
  app.add_flag_callback(
         "--grid-world", [&s] { slam::assume_simulated_robot(s.mapper, s.sensor, s.action); },
         "Preset for worlds whose walls are whole cells (every simulated log): --boundary-margin auto "
         "--likelihood-field faces --rot-var-per-trans2 0.01 (botlab/slam/world_model.hpp; measured in "
         "botlab/slam/README.md, 'Simulated runs')")
      ->group("Mode");

  auto* log = app.add_option("--log", o.log_path, "Process this LCM log offline, as fast as possible")
                  ->check(CLI::ExistingFile)
                  ->group("Input");
  auto* url =
      app.add_option("--lcm-url", o.lcm_url,
                     "Run live on this LCM URL (subscribe LIDAR, ODOMETRY and, with --gyro, MBOT_IMU; publish SLAM_*)")
          ->group("Input");
  log->excludes(url);

  auto* mapping = app.add_flag("--mapping-only", o.mapping_only, "Map from logged poses (no filter)")->group("Mode");
  app.add_option("--pose-channel", o.node.channels.reference,
                 "Mapping only: pose channel (SLAM_POSE, TRUE_POSE, ODOMETRY)")
      ->capture_default_str()
      ->group("Mode");
  app.add_option("--pose-clock", o.pose_clock,
                 "Clock of the pose channel's utime: auto (log for TRUE_POSE), robot, log")
      ->check(CLI::IsMember({"auto", "robot", "log"}))
      ->capture_default_str()
      ->group("Mode");
  auto* action =
      app.add_flag("--action-only", o.action_only, "Particle filter with the action model only, no map")->group("Mode");
  auto* loc = app.add_option("--localization-only", o.localization_map, "Localize on this .map (no mapping)")
                  ->check(CLI::ExistingFile)
                  ->group("Mode");
  mapping->excludes(action)->excludes(loc);
  action->excludes(loc);
}

// What is written: output log, map, trajectory, picture, report and its truth; what is published.
void add_output_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--out", o.offline.out_log, "Output log: the input events plus SLAM_POSE, SLAM_MAP, SLAM_PARTICLES")
      ->group("Output");
  app.add_option("--map-out", o.offline.map_out, "Write the final map as a .map file")->group("Output");
  app.add_option("--trajectory-out", o.offline.trajectory_out,
                 "Write the final trajectory as CSV utime,x_m,y_m,theta_rad (optimised when loops were closed)")
      ->group("Output");
  app.add_option("--png", o.offline.png, "Write the final map with the trajectories (truth green, slam red)")
      ->group("Output");
  app.add_option("--png-pixels-per-cell", o.offline.png_pixels_per_cell, "Scale of the --png picture")
      ->check(CLI::Range(1, 16))
      ->capture_default_str()
      ->group("Output");
  app.add_option("--report", o.offline.report, "Write a JSON report (counts, update times, accuracy)")->group("Output");
  app.add_option("--compare-map", o.offline.compare_map,
                 "Report the final map's agreement with this .map, as is and after the best rigid alignment")
      ->check(CLI::ExistingFile)
      ->group("Output");
  app.add_flag("--no-truth-map{false}", o.offline.truth_map_agreement,
               "Skip the report's agreement of the final map with the map drawn from the truth poses")
      ->group("Output");
  app.add_option("--truth-channel", o.offline.truth_channel, "Ground-truth pose channel for the report")
      ->capture_default_str()
      ->group("Output");
  app.add_option("--truth-align", o.truth_align,
                 "Truth frame: none, first-pose (truth in its own frame, e.g. OptiTrack), or best-fit")
      ->check(CLI::IsMember({"none", "first-pose", "best-fit"}))
      ->capture_default_str()
      ->group("Output");
  app.add_option("--map-period", s.map_period_s, "Publish SLAM_MAP at most this often [s]")
      ->capture_default_str()
      ->group("Output");
  app.add_option("--map-bytes-per-s", s.map_bytes_per_s,
                 "SLAM_MAP budget [bytes per second of log time, one byte per cell]: a map of N cells is published "
                 "at most every max(map-period, N / this) s; 0: no budget")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group("Output");
  app.add_flag("--no-particles", o.no_particles, "Do not publish SLAM_PARTICLES")->group("Output");
  app.add_flag("--quiet", o.quiet, "No progress line")->group("Output");
}

// The particle filter and its initial spread.
void add_filter_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--seed", s.seed, "Random seed (same seed, same output)")->capture_default_str()->group("Filter");
  app.add_option("--num-particles", s.filter.num_particles, "Particles")
      ->check(CLI::Range(1, slam::kMaxParticles))
      ->capture_default_str()
      ->group("Filter");
  app.add_option("--threads", s.filter.num_threads,
                 "Threads weighing the particles and scoring scan matches (0 = all cores; results do not depend on it)")
      ->check(CLI::Range(0, slam::ParticleFilterOptions::kMaxThreads))
      ->capture_default_str()
      ->group("Filter");
  app.add_option("--resample-ess-fraction", s.filter.resample_ess_fraction, "Resample when ESS < this x N")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group("Filter");
  app.add_option("--estimate-top-fraction", s.filter.estimate_top_fraction,
                 "Estimate from this fraction of the heaviest particles")
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str()
      ->group("Filter");
  app.add_flag("--augmented-mcl", s.filter.augmented.enabled,
               "Inject random particles when the likelihood drops (localization only)")
      ->group("Filter");
  app.add_option("--alpha-slow", s.filter.augmented.alpha_slow, "Augmented MCL long-term rate")
      ->capture_default_str()
      ->group("Filter");
  app.add_option("--alpha-fast", s.filter.augmented.alpha_fast, "Augmented MCL short-term rate")
      ->capture_default_str()
      ->group("Filter");
  app.add_option("--initial-pose", o.initial_pose, "Pose at the first scan: x y theta")->expected(3)->group("Filter");
  app.add_option("--initial-x-std", o.initial_x_std_m, "Initial spread [m] (default 0; localization only 0.05)")
      ->group("Filter");
  app.add_option("--initial-y-std", o.initial_y_std_m, "Initial spread [m] (default 0; localization only 0.05)")
      ->group("Filter");
  app.add_option("--initial-theta-std", o.initial_theta_std_rad,
                 "Initial spread [rad] (default 0; localization only 0.03)")
      ->group("Filter");
}

// The action model (Probabilistic Robotics 5.4) and the likelihood-field sensor model (6.4).
void add_model_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--k1,--rot-var-per-rot2", s.action.rot_var_per_rot2,
                 "Action model a1: rotation variance per rotation^2")
      ->capture_default_str()
      ->group("Action model");
  app.add_option("--rot-var-per-trans2", s.action.rot_var_per_trans2, "Action model a2 [rad^2/m^2]")
      ->capture_default_str()
      ->group("Action model");
  app.add_option("--k2,--trans-var-per-trans2", s.action.trans_var_per_trans2,
                 "Action model a3: translation variance per translation^2")
      ->capture_default_str()
      ->group("Action model");
  app.add_option("--trans-var-per-rot2", s.action.trans_var_per_rot2, "Action model a4 [m^2/rad^2]")
      ->capture_default_str()
      ->group("Action model");
  app.add_option("--min-trans-for-heading", s.action.min_trans_for_heading_m, "Shorter motions are pure rotations [m]")
      ->capture_default_str()
      ->group("Action model");

  app.add_option("--sigma-hit", s.sensor.sigma_hit_m, "Likelihood field sigma [m]")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--z-hit", s.sensor.z_hit, "Likelihood field Gaussian weight")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--z-random", s.sensor.z_random, "Likelihood field uniform weight")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--max-distance", s.sensor.max_distance_m, "Likelihood field distance clip [m]")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--occupied-min-log-odds", s.sensor.occupied_min_log_odds,
                 "Obstacle cells for the field: log-odds >= this")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--ray-stride", s.sensor.ray_stride, "Score every n-th ray")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--likelihood-scale", s.sensor.log_likelihood_scale, "Tempering of the scan log-likelihood")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option("--bilinear", s.sensor.bilinear, "Interpolate the field between its samples (true/false)")
      ->capture_default_str()
      ->group("Sensor model");
  app.add_option_function<std::string>(
         "--likelihood-field",
         [&s](const std::string& v) {
           s.sensor.field =
               v == "faces" ? slam::LikelihoodFieldKind::kObservedFaces : slam::LikelihoodFieldKind::kCellCentres;
         },
         "Distance the field scores: to occupied cell centres (centres, BotLab: a continuous world) or to observed "
         "wall faces (faces: a grid world, e.g. the simulator's; see botlab/slam/world_model.hpp)")
      ->check(CLI::IsMember({"centres", "faces"}))
      ->default_str("centres")
      ->group("Sensor model");
}

// The occupancy grid: log-odds, the endpoint rule, the ranges used, the new map's geometry.
void add_mapping_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--hit-odds", s.mapper.hit_odds, "Log-odds added to hit cells")
      ->check(CLI::Range(1, 127))
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--miss-odds", s.mapper.miss_odds, "Log-odds removed from passed cells")
      ->check(CLI::Range(1, 127))
      ->capture_default_str()
      ->group("Mapping");
  app.add_option_function<std::string>(
         "--boundary-margin",
         [&s](const std::string& v) {
           s.mapper.auto_boundary_margin = v == "auto";
           if (v == "auto" || v == "off") {
             s.mapper.boundary_margin_m = 0.0;
             return;
           }
           std::size_t used = 0;
           double m = -1.0;
           try {
             m = std::stod(v, &used);
           } catch (const std::exception&) {}
           if (used != v.size() || !(m >= 0.0 && m < 1.0)) {
             throw CLI::ValidationError("--boundary-margin",
                                        "expected off, auto or a margin in [0, 1) m, got '" + v + "'");
           }
           s.mapper.boundary_margin_m = m;
         },
         "Endpoint rule: an endpoint this close to its cell's far side [m, along the ray] hits the cell beyond; "
         "off: its own cell (BotLab); auto: --boundary-margin-noise-factor x the range noise estimated from the scans "
         "(a grid world, e.g. the simulator's)")
      ->default_str("off")
      ->group("Mapping");
  app.add_option("--boundary-margin-noise-factor", s.mapper.boundary_margin_noise_factor,
                 "Endpoint rule, auto margin: this many range-noise standard deviations")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--boundary-margin-max-cells", s.mapper.boundary_margin_max_cells,
                 "Endpoint rule, auto margin: at most this fraction of a cell")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--min-range", s.scan.min_range_m, "Shorter rays are dropped [m]")
      ->capture_default_str()
      ->group("Mapping");
  app.add_option_function<std::string>(
         "--max-range",
         [&s](const std::string& v) {
           if (v == "auto") {
             s.auto_max_range.enabled = true;
             return;
           }
           try {
             s.scan.max_range_m = std::stod(v);
           } catch (const std::exception&) {
             throw CLI::ValidationError("--max-range", "expected 'auto' or metres, got '" + v + "'");
           }
           s.auto_max_range.enabled = false;
         },
         "Longer rays are not hits [m], or auto: 1.5 x the first scans' 99th-percentile range, in [5, 20] m")
      ->default_str("auto")
      ->group("Mapping");
  app.add_option("--clear-beyond-max-range", s.scan.clear_beyond_max_range,
                 "Rays beyond max range clear free space up to it (true/false)")
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--map-width", s.map.width_cells, "New map width [cells]")->capture_default_str()->group("Mapping");
  app.add_option("--map-height", s.map.height_cells, "New map height [cells]")->capture_default_str()->group("Mapping");
  app.add_option("--meters-per-cell", s.map.meters_per_cell, "New map resolution [m]")
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--map-origin", o.map_origin, "New map's lower-left corner x y [m] (default: centred on the start)")
      ->expected(2)
      ->group("Mapping");
}

// The lidar's conventions and ray timing, the scan-matched proposal.
void add_lidar_and_matching_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--lidar-convention", o.convention,
                 "Sensor angle direction: clockwise (BotLab lidars) or counterclockwise")
      ->check(CLI::IsMember({"clockwise", "counterclockwise"}))
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--lidar-pose", o.lidar_pose, "Lidar pose in the robot frame: x y theta [m, m, rad] (default 0 0 0)")
      ->expected(3)
      ->group("Lidar");
  app.add_option("--ray-timing", o.ray_timing,
                 "Ray times: logged, spread over the scan period, or auto (logged when they span at least a quarter "
                 "of the period, as the simulator's do; spread otherwise, as the 2017 logs need)")
      ->check(CLI::IsMember({"auto", "logged", "spread"}))
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--utime-marks", o.utime_marks, "Spread timing: the scan utime marks scan-end or scan-start")
      ->check(CLI::IsMember({"scan-end", "scan-start"}))
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--ray-time-offset", o.ray_time_offset_s,
                 "Spread timing: added to every ray time [s] (the 2017 Sweep logs: -0.05)")
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--scan-matching", s.matching.enabled, "Full SLAM: scan-matched proposal (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-sparse-scans", s.matching.sparse_scan_trans_m,
                 "Matching engages once a scan moved this far from the previous one [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-window-sigmas", s.matching.window_sigmas, "Search window in prior standard deviations")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-correlation-inflation", s.matching.matcher.correlation_inflation,
                 "Match covariance x this (correlated rays)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-max-mahalanobis2", s.matching.max_mahalanobis2,
                 "A match farther from the motion prior than this squared Mahalanobis distance is an outlier")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-min-inliers", s.matching.matcher.min_inlier_fraction,
                 "A usable match needs this fraction of endpoints near walls")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--match-mapped-territory", s.matching.mapped_territory_radius_cells,
                 "Match only endpoints within this many cells of observed map cells (-1: all)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--track-in-local-submap", s.matching.track_in_local_submap_nodes,
                 "Once the back end's oldest local submap holds this many nodes, match and weigh each scan in it "
                 "instead of the global map (0: the global map)");
}

// The back end's final optimisation (loop_closure.hpp, FinalOptimizationOptions).
void add_final_optimization_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--final-passes", s.loop.final_optimization.passes,
                 "Final optimisation at the end of input: passes matching every node in the submaps near it (0: off)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-search-radius", s.loop.final_optimization.search_radius_m,
                 "Final optimisation: submaps with a node within this distance [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-node-spacing", s.loop.final_optimization.node_spacing_m,
                 "Final optimisation: nodes matched at least this far apart along the path [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-max-submaps", s.loop.final_optimization.max_submaps_per_node,
                 "Final optimisation: submaps matched per node (the nearest)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-inflation", s.loop.final_optimization.covariance_inflation,
                 "Final optimisation: its closures' covariance times this (on the closure matcher's)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option(
         "--final-observed-radius", s.loop.final_optimization.observed_radius_cells,
         "Final optimisation: match only endpoints within this many cells of the submap's observed cells (-1: all)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-window", s.loop.final_optimization.window_xy_m,
                 "Final optimisation: search window half-width [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--final-window-theta", s.loop.final_optimization.window_theta_rad,
                 "Final optimisation: search window half-width in heading [rad]")
      ->capture_default_str()
      ->group("Scan matching");
}

// Full SLAM's pose-graph back end (loop_closure.hpp).
void add_loop_closure_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--loop-closure", s.loop.enabled, "Full SLAM: close loops in a pose graph (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-min-path", s.loop.min_loop_path_m, "A loop spans at least this much path [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-search-radius", s.loop.search_radius_m, "Loop candidates within this distance [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-search-every", s.loop.search_every_m, "Loop closures are searched every this much path [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-max-candidates", s.loop.max_candidates, "Loop candidates tried per search (the nearest)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-node-distance", s.loop.node_distance_m, "A scan becomes a graph node after this motion [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-exclude-recent", s.loop.submap_excludes_recent_path,
                 "Closure submaps hold only nodes at least --loop-min-path behind the newest (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-redraw-min-shift", s.loop.redraw_min_shift_m,
                 "The map is redrawn after a closure that moved some node this much [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-window", s.loop.window_xy_m, "Loop search window half-width [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-inflation", s.loop.closure_covariance_inflation,
                 "Online loop closures: the closure match's covariance times this (>= 1)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-jump-mahalanobis2", s.loop.front_end_jump_mahalanobis2,
                 "A front-end step this far (squared Mahalanobis) from the odometry's translation gets the "
                 "odometry's in the pose graph (0: off)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-max-rms", s.loop.max_rms_distance_m,
                 "A closure's endpoints fit its local map within this RMS [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-huber", s.loop.graph.huber_scale,
                 "Loop closures' robust loss: Huber scale in standard deviations of their error")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-submap-stride", s.loop.submap_stride_m,
                 "Closure submaps' centres lie this far apart along the path [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-observed-radius", s.loop.observed_radius_cells,
                 "Closures match endpoints within this many cells of the local map's observed cells (-1: all)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--loop-node-scans-only", s.loop.local_maps_node_scans_only,
                 "Closures' local maps from the graph nodes' scans only (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
}

// Intra-submap edges of the back end (local_constraints.hpp).
void add_local_constraint_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--local-constraints", s.loop.local.enabled,
                 "Edges from each graph node to the submaps of its recent path (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-submap-path", s.loop.local.submap_path_m, "Path in one local submap [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-node-scans-only", s.loop.local.node_scans_only,
                 "Local-constraint submaps from the graph nodes' scans only (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-inflation", s.loop.local.covariance_inflation,
                 "Local constraints' match covariance inflation")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-window", s.loop.local.window_xy_m, "Local constraints' search window half-width [m]")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-front-end-measurement", s.loop.local.front_end_measurement,
                 "Local constraints measure the front end's relative pose, with the match's covariance (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
  app.add_option("--local-skip-degenerate", s.loop.local.skip_degenerate,
                 "No local constraint from a degenerate (corridor) match (true/false)")
      ->capture_default_str()
      ->group("Scan matching");
}

// Map growth, the spread ray order, and the odometry (gyro fusion, jump removal).
void add_growth_and_odometry_options(CLI::App& app, SlamProgramOptions& o) {
  slam::SlamOptions& s = o.slam;
  app.add_option("--map-growth", s.growth.enabled, "Grow the map when scans leave it (true/false)")
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--map-growth-margin", s.growth.margin_m, "Room added beyond a scan that left the map [m]")
      ->capture_default_str()
      ->group("Mapping");
  app.add_option("--first-ray-first", s.ray_timing.first_ray_first,
                 "Spread timing: the first array element was measured first (true/false)")
      ->capture_default_str()
      ->group("Lidar");
  app.add_option("--gyro", o.node.use_gyro, "Take the odometry's heading changes from the MBOT_IMU gyro (true/false)")
      ->capture_default_str()
      ->group("Odometry");
  app.add_option("--gyro-switch-threshold", o.node.gyro.switch_threshold_rad,
                 "Gyro heading used when it differs from odometry's by more than this per interval [rad]; 0: always")
      ->capture_default_str()
      ->group("Odometry");
  app.add_option("--odometry-max-speed", s.odometry.max_speed_mps, "Faster odometry steps are jumps, removed [m/s]")
      ->capture_default_str()
      ->group("Odometry");
}

}  // namespace

// In the order --help lists them (and --grid-world first: see add_input_and_mode_options).
void add_slam_options(CLI::App& app, SlamProgramOptions& o) {
  add_input_and_mode_options(app, o);
  add_output_options(app, o);
  add_filter_options(app, o);
  add_global_localization_options(app, o.slam, o.global);
  add_model_options(app, o);
  add_mapping_options(app, o);
  add_lidar_and_matching_options(app, o);
  add_loop_closure_options(app, o);
  add_local_constraint_options(app, o);
  add_final_optimization_options(app, o);
  add_growth_and_odometry_options(app, o);
}

void resolve_slam_options(SlamProgramOptions& o) {
  if (o.log_path.empty() == o.lcm_url.empty()) throw std::invalid_argument("give exactly one of --log and --lcm-url");
  slam::SlamOptions& s = o.slam;
  s.mode = o.mapping_only                ? slam::SlamMode::kMappingOnly
           : o.action_only               ? slam::SlamMode::kActionOnly
           : !o.localization_map.empty() ? slam::SlamMode::kLocalizationOnly
                                         : slam::SlamMode::kFullSlam;
  resolve_global_localization(o.global, s);
  o.node.reference_on_log_clock =
      o.pose_clock == "log" || (o.pose_clock == "auto" && o.node.channels.reference == channels::kTruePose);
  o.node.lidar_convention =
      o.convention == "clockwise" ? slam::AngleConvention::kClockwise : slam::AngleConvention::kCounterClockwise;
  o.node.publish_particles = !o.no_particles;
  s.ray_timing.mode = o.ray_timing == "spread"   ? slam::RayTimingOptions::Mode::kSpreadOverPeriod
                      : o.ray_timing == "logged" ? slam::RayTimingOptions::Mode::kLogged
                                                 : slam::RayTimingOptions::Mode::kAuto;
  s.ray_timing.utime_marks_scan_end = o.utime_marks == "scan-end";
  s.ray_timing.time_offset_us = seconds_to_us(o.ray_time_offset_s);
  const bool localizing = s.mode == slam::SlamMode::kLocalizationOnly && !s.initialize_over_free_space;
  s.initial_x_std_m = o.initial_x_std_m.value_or(localizing ? kLocalizationInitialXyStdM : 0.0);
  s.initial_y_std_m = o.initial_y_std_m.value_or(localizing ? kLocalizationInitialXyStdM : 0.0);
  s.initial_theta_std_rad = o.initial_theta_std_rad.value_or(localizing ? kLocalizationInitialThetaStdRad : 0.0);
  if (!o.initial_pose.empty()) s.initial_pose = {o.initial_pose[0], o.initial_pose[1], o.initial_pose[2]};
  if (!o.lidar_pose.empty()) s.lidar_pose = {o.lidar_pose[0], o.lidar_pose[1], o.lidar_pose[2]};
  s.map.origin = o.map_origin.empty() ? Point2{s.initial_pose.x - 0.5 * s.map.width_cells * s.map.meters_per_cell,
                                               s.initial_pose.y - 0.5 * s.map.height_cells * s.map.meters_per_cell}
                                      : Point2{o.map_origin[0], o.map_origin[1]};
  s.sensor.z_max_m = s.scan.max_range_m;
  o.offline.log_path = o.log_path;
  o.offline.truth_alignment = evaluation::alignment_named(o.truth_align);
  o.offline.progress = !o.quiet;
  s.check();
}

}  // namespace botlab
