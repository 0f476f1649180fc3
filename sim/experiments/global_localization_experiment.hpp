#pragma once
// Global localization on the simulator: the robot starts at a random pose on a known map and
// drives; SLAM in localization-only mode starts with no idea where it is (particles spread over
// the map's free space, slam::use_global_localization) and must find it and say so
// (slam::LocalizationConfidence).
//
// One trial, for a world and a trial seed:
//  - start: a uniformly random free cell of the world's map (log-odds < 0) whose distance to
//    every occupied or unknown cell exceeds start_clearance_m, a uniform heading;
//  - driving: RTR (botlab::RtrController, botlab explore's gains) on TRUE_POSE along A* paths
//    (botlab::planning, robot radius plan_radius_m) to random reachable goals drawn the same way,
//    one after another, enough for the whole trial. The controller uses the truth so that the
//    route does not depend on the estimate under test; the robot is moving from the first scan;
//  - SLAM: slam::SlamCore fed the simulator's ODOMETRY with the heading from its MBOT_IMU gyro
//    (slam::GyroOdometry, as the slam program does), and its LIDAR with the per-ray times as
//    the simulator stamps them; realistic noise (sim/lib/noise_presets.hpp);
//  - measured at every processed scan: the estimate's error against TRUE_POSE interpolated at
//    the scan's utime (the simulator has one clock, the lidar sits at the rotation centre).
//  - active disambiguation (disambiguate, issue 17): whenever SLAM reports the look-alike search
//    ambiguous (ScanOutcome::look_alikes with rivals) and the robot is not already on such a leg,
//    planning::choose_viewpoint picks a relative motion after which the places' expected scans
//    differ most (from the winner and the rivals, equally weighted), and the robot drives it
//    instead of its random route: the motion's path, in the robot's frame at that scan, is put
//    on the map by the true pose then (what odometry would do over the leg's metre or two; the
//    choice itself uses only SLAM's places and the map). When the leg is done (or after
//    leg_timeout_s) the robot drives a new random route from where it is. No viewpoint (a
//    symmetric world): the random route goes on.
// Per trial: the scan at which the test first became confident (1 = the first processed scan),
// the error then, whether the error stayed within tolerance_m and tolerance_rad at every scan
// from then to the end, the scans on which the test said confident while the error was
// outside the tolerance ("false confidence"), and the first scan from which the estimate stays
// within tolerance to the end whatever the test says. A trial succeeds when the test becomes
// confident within target_scans, the estimate is within tolerance then, and it stays so.
// Everything is a function of the worlds, the options and the seed.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "botlab/common/pose2.hpp"
#include "botlab/control/rtr_controller.hpp"
#include "botlab/planning/disambiguation_viewpoint.hpp"
#include "botlab/slam/gyro_odometry.hpp"
#include "botlab/slam/slam_core.hpp"
#include "sim/experiments/experiment_outputs.hpp"
#include "sim/experiments/experiment_support.hpp"

namespace botlab::sim::experiments {

struct GlobalLocalizationExperimentOptions {
  std::vector<std::string> world_paths;  // BotLab .map files
  int trials_per_world = 50;
  int first_trial = 0;             // trials first_trial .. first_trial + trials_per_world - 1 (their seeds)
  double duration_s = 20.0;        // simulated time per trial
  int target_scans = 20;           // the target: confident within this many scans
  double tolerance_m = 0.1;        // a correct estimate: within this distance ...
  double tolerance_rad = 0.1;      // ... and heading of the truth
  double start_clearance_m = 0.2;  // start poses and goals: this clear of walls and unknown
  double plan_radius_m = 0.17;     // A* robot radius (botlab explore's)
  double min_goal_distance_m = 0.5;
  NoisePreset noise = NoisePreset::kRealistic;  // run_global_localization_experiment: the setup's
  RtrOptions controller;                        // see default_global_localization_experiment()
  slam::SlamOptions slam;                       // see default_global_localization_experiment()
  bool gyro = true;                             // SLAM's heading changes from the gyro
  bool all_records = false;                     // per-scan records of every trial (default: each world's first)
  slam::GyroOdometryOptions gyro_options;
  bool disambiguate = false;  // drive to where the look-alike places differ (see the header)
  planning::ViewpointOptions viewpoint;
  double leg_timeout_s = 20.0;  // a disambiguation leg is given up after this long
};

// Global localization (slam::use_global_localization) with per-ray times as logged and the
// library's defaults otherwise; botlab explore's controller gains (kd 1.5, kw 2.5); 50 trials
// of 20 s per world.
GlobalLocalizationExperimentOptions default_global_localization_experiment();

struct ScanRecord {
  int scan = 0;      // 1-based
  double t_s = 0.0;  // scan utime [s of simulated time]
  Pose2 estimate;
  Pose2 truth;
  double error_m = 0.0;
  double error_rad = 0.0;  // |heading difference|
  bool confident = false;
  double position_std_m = 0.0;  // of the weighted set near the estimate (CloudSpread::near_*)
  double heading_std_rad = 0.0;
  double weight_near = 0.0;
  double fit_fraction = 0.0;
  std::size_t particles = 0;  // after the scan (resampled)
  // Hypotheses (while not confident) and the look-alike search (issue 17).
  int hypotheses = 0;           // modes of the weighted set
  double mode_weight = 0.0;     // the heaviest mode's share
  bool ambiguous = false;       // the last look-alike search found more than one place
  int places = 0;               // places that search found (0: none yet)
  bool searched = false;        // a search ran on this scan
  double winner_score = -1.0;   // its fine scores (-1: no search on this scan)
  double rival_score = -1.0;    // the best rival's (-1: none)
  Pose2 rival;                  // the best rival's pose
  double rival_error_m = -1.0;  // the best rival's distance from the truth
};

struct GlobalLocalizationTrial {
  std::string world;  // file stem
  int trial = 0;
  uint64_t seed = 0;
  Pose2 start;
  int scans = 0;  // processed
  std::optional<int> confident_scan;
  double confident_time_s = -1.0;  // since the first scan
  double error_at_confident_m = -1.0;
  double error_at_confident_rad = -1.0;
  bool correct_at_confident = false;  // within tolerance then
  double fit_at_confident = -1.0;     // the scan's fit fraction then (LocalizationConfidence)
  double min_fit_after = -1.0;        // the least fit fraction from then on
  bool stayed_correct = false;        // within tolerance at every scan from confident_scan on
  double max_error_after_m = 0.0;     // from confident_scan on
  double max_error_after_rad = 0.0;
  double rms_error_after_m = 0.0;
  int false_confident_scans = 0;  // confident while outside the tolerance
  int confidence_losses = 0;
  std::optional<int> truth_converged_scan;  // first scan from which the error stays within tolerance
  std::optional<int> ambiguous_scan;        // first scan reported ambiguous (look-alike places found)
  int ambiguous_scans = 0;                  // scans reported ambiguous
  int max_places = 0;                       // the most places a look-alike search found
  int searches = 0;                         // look-alike searches
  bool ambiguous_at_end = false;
  int disambiguation_legs = 0;    // viewpoints driven to
  int no_viewpoint = 0;           // ambiguous searches for which no useful viewpoint was found
  double disambiguation_m = 0.0;  // the legs' planned path lengths, summed
  bool right_by_end = false;      // confident within the trial and within tolerance from then on
  bool success = false;
  std::size_t max_particles = 0;    // the most any scan weighted (the initial spread)
  std::size_t final_particles = 0;  // after the last scan
  double driven_m = 0.0;            // true path length
  uint64_t collisions = 0;
  double cpu_s = 0.0;               // SLAM's processing time
  std::vector<ScanRecord> records;  // each world's first trial (or all: all_records)
};

struct GlobalLocalizationWorldSummary {
  std::string world;
  int trials = 0;
  int successes = 0;
  int confident = 0;                // became confident at all
  int within_target = 0;            // confident within target_scans
  int false_confidence_trials = 0;  // any false-confident scan
  int wrong_at_confidence = 0;      // outside the tolerance when it became confident
  int ambiguous_trials = 0;         // reported ambiguous at some scan
  int ambiguous_at_end = 0;         // ... and still at the end
  int right_by_end = 0;             // confident within the trial (any scan) and right from then on
  int disambiguation_legs = 0;      // over the trials
  int trials_with_legs = 0;
  // Over the trials that became confident (-1 when none did).
  double scans_median = -1.0, scans_p95 = -1.0, scans_max = -1.0;
  double rms_after_median_m = -1.0;  // median over trials of the RMS error after convergence
  double cpu_per_scan_ms = 0.0;
};

struct GlobalLocalizationResult {
  GlobalLocalizationExperimentOptions options;
  std::vector<GlobalLocalizationTrial> trials;
  std::vector<GlobalLocalizationWorldSummary> worlds;
  GlobalLocalizationWorldSummary all;  // every trial of every world
};

// One trial (observers: the extra SimObservers of the run, e.g. a log writer).
GlobalLocalizationTrial run_global_localization_trial(const OccupancyGrid& map, const std::string& world_name,
                                                      int trial, uint64_t seed,
                                                      const GlobalLocalizationExperimentOptions& options,
                                                      const std::vector<SimObserver*>& observers = {},
                                                      bool keep_records = false);

GlobalLocalizationWorldSummary summarize(const std::string& world, const std::vector<GlobalLocalizationTrial>& trials,
                                         int target_scans);

// Every trial of every world; the first trial of the first world goes to setup.observers.
// Trial t of world w has seed setup.seed * 1000003 + w * 1000 + t. Throws InputError for an
// unreadable world, std::invalid_argument when a world has no valid start.
GlobalLocalizationResult run_global_localization_experiment(const RunSetup& setup,
                                                            const GlobalLocalizationExperimentOptions& options);

nlohmann::json to_json(const GlobalLocalizationResult& result);

// For botlab-sim-experiment: claims hold when every world's success rate is at least 95%.
ExperimentOutput global_localization_output(const RunSetup& setup, const GlobalLocalizationExperimentOptions& options);

}  // namespace botlab::sim::experiments
