#pragma once
// The SLAM processing core: fed odometry, reference poses and lidar scans (plain types, robot
// clock), it runs one of BotLab's four modes and reports each processed scan. The same object
// serves the offline runner (`slam --log`) and the live LCM node. Its results never depend on a
// clock (it only measures its own update time), so a run is a function of its inputs and seed.
//
//  kFullSlam          particle filter (odometry action model + likelihood field on the map
//                     built so far), map updated from the estimate after every scan; starts
//                     from an empty map at initial_pose, which defines the map frame.
//  kMappingOnly       the map from poses given on a reference channel (no filter).
//  kActionOnly        the particle filter with the action model only: no sensor, no map.
//  kLocalizationOnly  the particle filter against a fixed prior map; from initial_pose, or
//                     (global localization) spread over the map's free space. A convergence
//                     test (localization_confidence.hpp) reports on every scan whether the
//                     estimate can be trusted.
//
// Pairing: a scan waits until its pose source (odometry, or the reference poses) reaches the
// scan's last ray time (with spread ray timing, the first scan also waits for the second, which
// gives the scan period), then each ray is placed with the source's pose at the ray's time
// relative to the pose at the scan's utime (the moving-scan correction), and the filter
// estimate is the pose at the scan's utime. A scan that cannot be paired within max_wait_s of
// newer scans, or at finish(), is dropped and counted.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/action_model.hpp"
#include "botlab/slam/global_localization.hpp"
#include "botlab/slam/hypothesis_tracker.hpp"
#include "botlab/slam/improved_proposal.hpp"
#include "botlab/slam/lidar_scan.hpp"
#include "botlab/slam/localization_confidence.hpp"
#include "botlab/slam/loop_closure.hpp"
#include "botlab/slam/map_schedule.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/pose_history.hpp"
#include "botlab/slam/scan_matcher.hpp"
#include "botlab/slam/scan_projection.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

enum class SlamMode { kFullSlam, kMappingOnly, kActionOnly, kLocalizationOnly };

// A new map's placement (full SLAM and mapping only). Default: BotLab's 10 m x 10 m at 5 cm,
// centred on the start.
struct MapGeometry {
  int width_cells = 200;
  int height_cells = 200;
  double meters_per_cell = 0.05;
  Point2 origin{-5.0, -5.0};  // world position of cell (0, 0)'s lower-left corner [m]
};

// Full SLAM's scan-matched proposal (improved_proposal.hpp): each scan is matched to the map
// around the predicted particles' mean, in a window of window_sigmas of their spread, and the
// particles are moved to the product of the motion prior and the match.
// When: from the first scan whose odometry moved at least sparse_scan_trans_m since the previous
// scan (scans far apart for the motion model: the Radish building logs, up to 0.34-1.8 m; a
// course robot's 5 Hz lidar moves at most 0.12 m per scan and the simulator's 10 Hz one 0.04 m, where
// the odometry proposal is better than a match's per-scan jitter: botlab/slam/README.md), and then
// for every scan that moved (a still robot's scans are not matched: the matches' small errors
// would add up). The pose-graph back end engages at the same scan.
struct ScanMatchingOptions {
  bool enabled = true;
  double sparse_scan_trans_m = 0.15;
  double min_motion_trans_m = 0.001;  // a scan with less motion than both is "still"
  double min_motion_rot_rad = 0.001;
  // The matcher, its covariance inflated 150x for the correlation of a scan's rays (the
  // matcher's own default is 10x; closures keep it): with 10x the matches were trusted over the
  // motion prior and their per-scan noise became the trajectory's (measured on the Radish imports,
  // botlab/slam/README.md "Building scale": aces seeds 1-8 ATE 0.26 -> 0.14 m, RPE d=1 0.036 ->
  // 0.027 m; csail seeds 1-3 about equal; freiburg-079 0.072 -> 0.064 m).
  ScanMatcherOptions matcher = [] {
    ScanMatcherOptions m;
    m.correlation_inflation = 150.0;
    return m;
  }();
  double window_sigmas = 3.0;
  // Floors of the prior's standard deviations (a still robot's cloud has none).
  double prior_min_xy_std_m = 0.002;
  double prior_min_theta_std_rad = 0.001;
  // Odometry error the action model may not cover (a heading drift while driving straight, a
  // wheel-radius error), added to the predicted particles' covariance before it becomes the
  // proposal's prior: standard deviations per metre travelled and per radian turned since the
  // previous scan. The defaults cover 5 % odometry (the Radish imports' synthesized noise).
  double prior_xy_std_per_m = 0.05;
  double prior_theta_std_per_m = 0.05;  // [rad/m]
  double prior_theta_std_per_rad = 0.05;
  // A match farther from the prior than this squared Mahalanobis distance under the sum of both
  // covariances (3 degrees of freedom: 16.3 is the 99.9 % point) is an outlier, a scan matched in
  // the wrong place; the particles then keep the motion model's proposal (as GMapping falls back
  // when its matcher fails).
  double max_mahalanobis2 = 16.3;
  // Once matching has engaged, the scan is matched and weighed with only the endpoints that land
  // (at the predicted pose) within mapped_territory_radius_cells of a cell the map has observed
  // (-1: every endpoint), scan_matcher.hpp's endpoints_on_observed_cells: without the rule every
  // match entering new territory is biased backwards, toward the known map. Measured on the aces
  // import: 0.3-0.5 m per scan against 1 m steps without it (ATE 0.66 m), none with it (0.16 m).
  int mapped_territory_radius_cells = 1;
  // 0: scans are matched and weighed in the global map. N >= 1: once the back end runs and its
  // oldest active local submap (local_constraints.hpp) holds N nodes, each scan is matched and
  // weighed in that submap instead (Cartographer's local SLAM, Hess et al. 2016, section IV): the
  // front end then follows its own last metres, and only the back end's closures tie it to the
  // old parts of the map (a corridor entered toward a stretch mapped long before no longer pulls
  // the front end onto that stretch's old error).
  int track_in_local_submap_nodes = 0;

  void check() const;  // throws std::invalid_argument naming the field
};

// Growing the map when the robot leaves it (full SLAM and mapping only): when more than
// min_outside_fraction of a scan's hits end outside the map, it grows to cover the scan's rays
// plus margin_m on each side, each side at most max_cells_per_side cells; beyond that the world
// has left the map and SlamCounters::scans_beyond_map says so.
struct MapGrowthOptions {
  bool enabled = true;
  double min_outside_fraction = 0.02;
  double margin_m = 5.0;
  int max_cells_per_side = 20000;

  void check() const;
};

// The longest range used as a hit, read from the lidar's own data: `quantile` of the valid
// ranges of the first `scans` scans received times `factor`, clamped to [min_m, max_m]; until
// `scans` have arrived, each scan uses the value from the scans received so far (no scan waits
// for the choice: its pose would be published late). A 10 m course arena's lidar never reads much past 3 m (the 2017
// logs' 99th percentile: 2.0-3.0 m), so its rays keep BotLab's 5 m; a building's lidar reads
// tens of metres down corridors (aces 26 m, csail 14 m) and gets up to 20 m, beyond which a
// 5 cm grid's angular resolution, and a cheap lidar's accuracy, are spent.
struct AutoMaxRangeOptions {
  bool enabled = true;
  double quantile = 0.99;
  double factor = 1.5;
  double min_m = 5.0;
  double max_m = 20.0;
  // 5: the scans the choice was first made from (those that waited for the ray timing's
  // decision); from the first scan alone, aces' max range came out shorter and its ATE over
  // seeds 1-8 worse (0.128 -> 0.168 m).
  int scans = 5;

  void check() const;
};

struct SlamOptions {
  SlamMode mode = SlamMode::kFullSlam;
  uint64_t seed = 1;
  MapGeometry map;
  Pose2 initial_pose;  // the pose at the first processed scan; defines the map frame
  // Initial particle spread around initial_pose (standard deviations).
  double initial_x_std_m = 0.0;
  double initial_y_std_m = 0.0;
  double initial_theta_std_rad = 0.0;
  // Localization only: spread the particles over the prior map's free space instead (global
  // localization; use_global_localization() sets it with the filter options that go with it).
  bool initialize_over_free_space = false;
  GlobalLocalizationOptions global;          // the spread, and the free space augmented MCL injects into
  LocalizationConfidenceOptions confidence;  // localization only
  HypothesisTrackerOptions hypotheses;       // global localization: modes and look-alike places
  // The lidar's pose in the robot (odometry) frame: rays start from robot pose ∘ lidar_pose.
  Pose2 lidar_pose;
  ScanFilterOptions scan;
  AutoMaxRangeOptions auto_max_range;  // when enabled, replaces scan.max_range_m (see above)
  RayTimingOptions ray_timing;
  OccupancyMapperOptions mapper;
  ActionModelOptions action;
  SensorModelOptions sensor;
  ParticleFilterOptions filter;
  ScanMatchingOptions matching;
  MapGrowthOptions growth;
  LoopClosureOptions loop;                   // full SLAM's pose-graph back end (loop_closure.hpp)
  PoseHistoryOptions odometry;               // jump repair on by default
  PoseHistoryOptions reference{0.5, false};  // logged poses are taken as they are
  double map_period_s = 1.0;                 // a map is due at most this often (robot clock)
  // ... and at most at this many bytes per second of the robot clock, one byte per cell (0: no
  // budget): a map of N cells is due every max(map_period_s, N / map_bytes_per_s) (map_schedule.hpp).
  double map_bytes_per_s = 250000.0;
  double max_wait_s = 1.0;  // how long a scan may wait for its poses
  // Full SLAM: the likelihood field follows every scan's cell state flips. false (the default,
  // the filter's behaviour on every log measured): the field is updated on the scans that flip an
  // obstacle, and the free-only flips (which move the observed faces) wait for the next such
  // scan. `botlab explore --slam-field-every-scan true` sets it (measured, not the default:
  // botlab/explore/README.md, "The field after every scan").
  bool field_follows_every_scan = false;

  void check() const;  // checks every part; throws std::invalid_argument
};

struct SlamCounters {
  uint64_t scans_received = 0;
  uint64_t scans_processed = 0;
  uint64_t scans_inconsistent = 0;  // rejected by scan_problem (array lengths)
  uint64_t scans_unpaired = 0;      // no pose for their times, dropped
  uint64_t scans_out_of_order = 0;  // not later than the previous scan, dropped
  ScanRayCounts rays;
  uint64_t filter_updates = 0;
  uint64_t resamples = 0;
  uint64_t injected_particles = 0;
  uint64_t degenerate_updates = 0;
  uint64_t respreads = 0;                // global localization started over (see SlamOptions::global)
  uint64_t field_rebuilds = 0;           // whole-field recomputations
  uint64_t field_tile_updates = 0;       // scans whose field changes were applied tile by tile
  int64_t sparse_from_scan = -1;         // the scan (0-based, processed) where matching engaged; -1: never
  uint64_t scan_matches = 0;             // scans matched for the proposal
  uint64_t scan_matches_used = 0;        // ... whose match was usable and moved the particles
  uint64_t scan_matches_degenerate = 0;  // ... constrained along one direction only
  uint64_t scan_matches_rejected = 0;    // usable matches too far from the prior (outliers)
  uint64_t map_growths = 0;
  uint64_t loop_closures = 0;     // closures that corrected the frame
  uint64_t map_redraws = 0;       // ... and moved some node enough for the map to be redrawn
  uint64_t scans_beyond_map = 0;  // scans with hits outside a map that could grow no more
  // Ray timing kAuto: scans per RayTimingChoice (logged, spread, logged-irregular, logged-partial-turn,
  // logged-rate-unknown).
  uint64_t ray_timing[kRayTimingChoices] = {};
  // Scan-to-map residual: each scored endpoint, placed with the scan's estimate, against the
  // map before that scan's update (distance to the nearest obstacle, clipped at the sensor
  // model's max_distance_m). A truth-free measure of how well the scans fit together.
  uint64_t residual_rays = 0;
  double residual_sum_sq_m2 = 0.0;
};

struct ScanOutcome {
  TimestampUs utime = 0;  // the scan's utime, which the pose is for (robot clock)
  Pose2 pose;
  std::size_t particles = 0;  // in the filter after the scan (0 in mapping only)
  // Localization only, after a filter update: the convergence test's verdict on this scan.
  std::optional<ConfidenceStatus> confidence;
  // Global localization while not confident: the particle set's modes, heaviest first, and the
  // look-alike search when this scan ran one.
  std::vector<PoseHypothesis> hypotheses;
  std::optional<LookAlikeResult> look_alikes;
  bool map_due = false;                  // a map should be published with this pose
  double update_time_ms = 0.0;           // processing time of this scan (measurement, not an input)
  std::optional<ScanMatchResult> match;  // full SLAM: the scan match behind the proposal
  bool loop_closed = false;              // full SLAM: a loop closed with this scan (the map was redrawn)
};

class SlamCore {
 public:
  // kLocalizationOnly needs `prior_map`; the other modes ignore it. Throws
  // std::invalid_argument for bad options or a missing map.
  SlamCore(SlamOptions options, std::optional<OccupancyGrid> prior_map = std::nullopt);

  // Each returns the scans processed because of the new input, in time order.
  std::vector<ScanOutcome> add_odometry(const StampedPose2& odometry);
  std::vector<ScanOutcome> add_reference_pose(const StampedPose2& pose);
  std::vector<ScanOutcome> add_scan(LidarScan scan);
  // End of input: processes the waiting scans that can still be paired, then (full SLAM with the
  // back end engaged) the back end's final optimisation, which moves the optimised trajectory,
  // the map (redrawn) and the particles, not the poses already reported.
  std::vector<ScanOutcome> finish();

  bool has_map() const { return options_.mode != SlamMode::kActionOnly; }
  const OccupancyGrid& map() const { return map_; }
  const std::vector<Particle>& particles() const { return filter_.particles(); }
  // Localization only: the convergence test's state after the last filter update.
  const ConfidenceStatus& confidence() const { return confidence_.status(); }
  const SlamCounters& counters() const { return counters_; }
  // Full SLAM's back end (nullopt in the other modes).
  const std::optional<LoopClosingBackend>& backend() const { return backend_; }
  // Full SLAM with the back end engaged: every scan the back end holds, at its pose in the
  // optimised graph (after every loop closure so far), with the scan's utime. This is the
  // smoothed trajectory full SLAM is evaluated on (Kuemmerle et al. 2009); the poses published
  // per scan are the online (filtered) estimate. Empty when the back end never engaged.
  std::vector<StampedPose2> optimized_trajectory() const;
  // The final optimisation's processing time, map redraw included (a measurement, not an input;
  // 0 until finish() ran it).
  double final_optimization_ms() const { return final_optimization_ms_; }
  const PoseHistoryCounters& odometry_counters() const { return odometry_.counters(); }
  const PoseHistoryCounters& reference_counters() const { return reference_.counters(); }
  const SlamOptions& options() const { return options_; }
  // The lidar's steady sweep period as the scans' arrivals show it (nullopt: irregular or unknown).
  std::optional<TimestampUs> steady_scan_period_us() const { return scan_period_.steady_period_us(); }
  TimestampUs median_scan_gap_us() const { return scan_period_.median_gap_us(); }
  // The max range in use [m] (auto: once chosen) and whether it was chosen from the data.
  double max_range_m() const { return scan_filter_.max_range_m; }
  bool max_range_from_data() const { return max_range_scans_ > 0 && options_.auto_max_range.enabled; }

 private:
  const PoseHistory& pose_source() const;
  std::vector<ScanOutcome> drain(bool at_end);
  ScanOutcome process(LidarScan& scan);
  // Global localization after a lost confidence or a mismatch: a fresh spread joins the set.
  void respread();
  // Full SLAM: matches the scan and moves the predicted particles into the scan-matched proposal.
  // Where a scan is matched and weighed: the global map, or a local submap in its anchor's frame
  // (ScanMatchingOptions::track_in_local_submap_nodes); `to_frame` takes map poses into it.
  struct MatchFrame {
    const OccupancyGrid* map = nullptr;
    const LikelihoodField* field = nullptr;
    Pose2 to_frame;    // map -> frame
    Pose2 from_frame;  // frame -> map
  };
  MatchFrame match_frame();
  // Full SLAM: the motion prior of a scan to be matched (nullopt: no match for this scan).
  std::optional<PoseGaussian> motion_prior(const OdometryMotion& motion, bool have_endpoints);
  // The scan matched in `frame` around the prior, the result in the map's frame.
  ScanMatchResult match_in(const MatchFrame& frame, const std::vector<Point2>& endpoints, const PoseGaussian& prior);
  // Moves the predicted particles into the scan-matched proposal, unless the match is unusable
  // or an outlier.
  std::optional<ScanMatchedProposal> propose(const PoseGaussian& prior, const ScanMatchResult& match);
  // Grows the map when the scan (world frame) leaves it; true when it grew.
  bool grow_map(const ProjectedScan& world_scan);
  // process's steps, in order. localize: predict, propose, weigh the particles (every mode but
  // mapping only); sets outcome.pose, .match and, in localization only, .confidence, .hypotheses
  // and .look_alikes.
  void localize(const ProjectedScan& robot_rays, const Pose2& source_pose, ScanOutcome& outcome);
  // The filter's measurement update with the scan's endpoints (and the proposal's correction).
  void weigh_particles(const std::vector<Point2>& endpoints, const std::optional<ScanMatchedProposal>& proposal,
                       const MatchFrame& frame);
  // Localization only: the modes, the confidence test and the look-alike search (issue 17).
  void track_global_localization(const Pose2& source_pose, const std::vector<Point2>& endpoints,
                                 std::size_t fitting_endpoints, ScanOutcome& outcome);
  // Full SLAM on sparse scans: the pose graph gains the scan; after a closure the particles and
  // outcome.pose follow the optimised frame. True when the map was redrawn.
  bool add_to_pose_graph(TimestampUs utime, const ProjectedScan& robot_rays, ScanOutcome& outcome);
  // Full SLAM and mapping only: the scan drawn into the map (grown first if it left it) and the
  // likelihood field brought up to date.
  void update_map(const ProjectedScan& robot_rays, const Pose2& estimate);

  SlamOptions options_;
  OccupancyMapper mapper_;
  OdometryActionModel action_model_;
  SensorModel sensor_model_;
  ScanMatcher matcher_;
  LikelihoodField field_;
  std::vector<CellIndex> field_flips_;  // full SLAM: state flips not yet given to field_
  ParticleFilter filter_;
  std::optional<LoopClosingBackend> backend_;
  std::vector<TimestampUs> backend_scan_utimes_;  // per scan given to the back end
  LocalizationConfidence confidence_;
  std::optional<PoseSampler> injector_;
  std::optional<FreeSpace> free_space_;          // localization only, with augmented MCL or a global start
  std::optional<HypothesisTracker> hypotheses_;  // global localization
  OccupancyGrid map_;
  PoseHistory odometry_;
  PoseHistory reference_;
  struct WaitingScan {
    LidarScan scan;
    bool times_final = false;                   // ray times assigned (spread timing needs the next scan's utime)
    std::optional<TimestampUs> previous_utime;  // the scan received before it
  };
  // Assigns the ray times of the waiting scans that can be decided now (RayTimingOptions).
  void finalize_ray_times(bool at_end);
  void finish_pose_graph();  // times finish_pose_graph_steps
  void finish_pose_graph_steps();
  void redraw_from_graph();  // the map and its field from the optimised graph
  // Auto max range: a received scan's ranges join the choice while it reads its first scans.
  void pool_max_range(const LidarScan& scan);
  ScanFilterOptions scan_filter_;  // options_.scan with the max range in use
  double final_optimization_ms_ = 0.0;
  bool sparse_scans_ = false;           // the scan-matched proposal and the back end are engaged
  int max_range_scans_ = 0;             // scans read by the auto max range so far
  std::vector<double> max_range_pool_;  // their valid ranges [m] (released once chosen)
  ScanPeriodEstimator scan_period_;
  std::deque<WaitingScan> waiting_;
  std::optional<TimestampUs> last_scan_utime_;  // newest scan received
  std::optional<Pose2> last_source_pose_;       // pose source at the last processed scan
  std::optional<TimestampUs> last_map_utime_;
  SlamCounters counters_;
};

const char* mode_name(SlamMode mode);

// Turns `options` into global localization on a prior map (mode kLocalizationOnly): particles
// spread over free space (options.global), augmented MCL (recovery from a wrong convergence:
// PR table 8.3) and KLD-sampling (many particles while spread, few once converged; the filter's
// num_particles becomes the least count). Other options are kept.
void use_global_localization(SlamOptions& options);

}  // namespace botlab::slam
