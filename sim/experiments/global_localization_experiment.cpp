#include "sim/experiments/global_localization_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "botlab/common/map_file.hpp"
#include "botlab/common/statistics.hpp"
#include "botlab/evaluation/trajectory_comparison.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"
#include "botlab/common/random.hpp"
#include "sim/lib/rtr_source.hpp"
#include "sim/lib/simulation.hpp"

namespace botlab::sim::experiments {
namespace {

// Cells of the known map (free, every occupied or unknown cell farther than clearance_m).
std::vector<CellIndex> clear_cells(const planning::DistanceGrid& grid, const OccupancyGrid& map, double clearance_m) {
  std::vector<CellIndex> cells;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const CellIndex c{x, y};
      if (map.log_odds(c) < 0 && grid.is_clear(c, clearance_m)) cells.push_back(c);
    }
  }
  return cells;
}

Point2 random_point(const std::vector<CellIndex>& cells, const OccupancyGrid& map, Rng& rng) {
  const CellIndex c = cells[rng.below(cells.size())];
  return map.cell_center(c);
}

// A* paths to random reachable goals, one after another from `start`, until they add up to
// length_m (or 50 goals have been tried without one found).
std::vector<Pose2> random_route(const OccupancyGrid& map, const planning::DistanceGrid& grid,
                                const std::vector<CellIndex>& cells, const Pose2& start, double length_m,
                                const GlobalLocalizationExperimentOptions& o, Rng& rng) {
  planning::AstarOptions ao;
  ao.robot_radius_m = o.plan_radius_m;
  planning::AstarPlanner planner(ao);
  std::vector<Point2> points{{start.x, start.y}};
  double total = 0.0;
  int failures = 0;
  while (total < length_m && failures < 50) {
    const Point2 from = points.back();
    const Point2 goal = random_point(cells, map, rng);
    if (std::hypot(goal.x - from.x, goal.y - from.y) < o.min_goal_distance_m) {
      ++failures;
      continue;
    }
    const planning::PlanResult plan = planner.plan(grid, from, goal);
    if (!plan.found()) {
      ++failures;
      continue;
    }
    for (std::size_t i = 1; i < plan.waypoints.size(); ++i) {
      const Point2& a = points.back();
      const Point2& b = plan.waypoints[i];
      total += std::hypot(b.x - a.x, b.y - a.y);
      points.push_back(b);
    }
  }
  // Each waypoint faces the next (RTR turns to the next one anyway); the last keeps the heading.
  std::vector<Pose2> route;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Point2& b = points[i];
    const Point2& next = i + 1 < points.size() ? points[i + 1] : b;
    const Point2& prev = points[i - 1];
    const double heading =
        i + 1 < points.size() ? std::atan2(next.y - b.y, next.x - b.x) : std::atan2(b.y - prev.y, b.x - prev.x);
    route.push_back({b.x, b.y, heading});
  }
  return route;
}

slam::LidarScan to_slam_scan(const LidarScan& scan) {
  slam::LidarScan s;
  s.utime = scan.utime;
  s.convention = slam::AngleConvention::kClockwise;
  s.ranges_m.reserve(scan.rays.size());
  for (const LidarRay& r : scan.rays) {
    s.ranges_m.push_back(static_cast<float>(r.range_m));
    s.angles_rad.push_back(static_cast<float>(r.theta_rad));
    s.ray_times_us.push_back(r.utime);
  }
  return s;
}

// Feeds the simulator's outputs to SLAM and scores each processed scan against the truth.
class LocalizationObserver : public SimObserver {
 public:
  LocalizationObserver(slam::SlamCore& core, const GlobalLocalizationExperimentOptions& o)
      : core_(core), options_(o), gyro_(o.gyro_options) {}

  void on_imu(const ImuReading& r) override {
    if (options_.gyro) handle(feed(gyro_.add_gyro(r.utime, r.gyro_z_radps)));
  }
  void on_odometry(TimestampUs utime, const Pose2& pose) override {
    if (options_.gyro) {
      handle(feed(gyro_.add_odometry({utime, pose})));
    } else {
      handle(core_.add_odometry({utime, pose}));
    }
  }
  void on_lidar(const LidarScan& scan) override { handle(core_.add_scan(to_slam_scan(scan))); }
  void on_true_pose(const StampedPose2& p) override {
    if (!truth_.empty()) driven_m_ += std::hypot(p.pose.x - truth_.back().pose.x, p.pose.y - truth_.back().pose.y);
    truth_.push_back(p);
  }

  void finish() { handle(core_.finish()); }
  // Called after each processed scan with the truth at its utime and the newest truth.
  std::function<void(const slam::ScanOutcome&, const Pose2& truth_at_scan, const StampedPose2& truth_now)> on_outcome;
  std::vector<ScanRecord> records;
  double cpu_s = 0.0;
  double driven_m() const { return driven_m_; }
  int confidence_losses = 0;
  std::size_t max_particles = 0;

 private:
  std::vector<slam::ScanOutcome> feed(const std::vector<StampedPose2>& poses) {
    std::vector<slam::ScanOutcome> out;
    for (const StampedPose2& p : poses) {
      std::vector<slam::ScanOutcome> more = core_.add_odometry(p);
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }
  void handle(const std::vector<slam::ScanOutcome>& outcomes) {
    for (const slam::ScanOutcome& o : outcomes) {
      cpu_s += o.update_time_ms * 1e-3;
      const std::optional<Pose2> truth = evaluation::pose_at(truth_, o.utime, 50000);
      if (!truth) continue;  // never: the truth runs at 100 Hz from time 0
      ScanRecord r;
      r.scan = static_cast<int>(records.size()) + 1;
      r.t_s = us_to_seconds(o.utime);
      r.estimate = o.pose;
      r.truth = *truth;
      r.error_m = distance(o.pose, *truth);
      r.error_rad = std::abs(angle_diff(o.pose.theta, truth->theta));
      r.particles = o.particles;
      // The set this scan weighted (before KLD resampled it) counts too: the initial spread.
      max_particles = std::max({max_particles, o.particles, o.confidence ? o.confidence->spread.particles : 0});
      if (o.confidence) {
        r.confident = o.confidence->confident;
        r.position_std_m = o.confidence->spread.near_position_std_m;
        r.heading_std_rad = o.confidence->spread.near_heading_std_rad;
        r.weight_near = o.confidence->spread.weight_near;
        r.fit_fraction = o.confidence->fit_fraction;
        confidence_losses += o.confidence->lost_confidence;
        r.ambiguous = o.confidence->ambiguous;
        r.places = o.confidence->places;
        r.searched = o.confidence->searched;
        r.mode_weight = o.confidence->mode_weight;
      } else if (!records.empty()) {
        r.confident = records.back().confident;  // no update on this scan: the verdict stands
      }
      r.hypotheses = static_cast<int>(o.hypotheses.size());
      if (o.look_alikes) {
        r.winner_score = o.look_alikes->winner.score;
        if (!o.look_alikes->rivals.empty()) {
          r.rival = o.look_alikes->rivals.front().pose;
          r.rival_score = o.look_alikes->rivals.front().score;
          r.rival_error_m = distance(r.rival, *truth);
        }
      }
      records.push_back(r);
      if (on_outcome) on_outcome(o, *truth, truth_.back());
    }
  }

  slam::SlamCore& core_;
  const GlobalLocalizationExperimentOptions& options_;
  slam::GyroOdometry gyro_;
  std::vector<StampedPose2> truth_;
  double driven_m_ = 0.0;
};

// Route in the start frame (RTR's) from world poses.
std::vector<Pose2> in_start_frame(const Pose2& start, std::vector<Pose2> route) {
  const Pose2 to_start = start.inverse();
  for (Pose2& w : route) w = to_start.compose(w);
  return route;
}

// Active disambiguation (see the header): drives to a viewpoint while SLAM is ambiguous.
class Disambiguator {
 public:
  Disambiguator(const OccupancyGrid& map, const planning::DistanceGrid& grid, const std::vector<CellIndex>& cells,
                const GlobalLocalizationExperimentOptions& o, const Pose2& start, RtrCommandSource& source,
                uint64_t seed)
      : map_(map),
        grid_(grid),
        cells_(cells),
        options_(o),
        start_(start),
        source_(source),
        rng_(seed, "disambiguation_route") {}

  void on_outcome(const slam::ScanOutcome& outcome, const Pose2& truth_at_scan, const StampedPose2& truth_now) {
    if (leg_started_us_) {
      const bool timed_out = truth_now.utime - *leg_started_us_ > seconds_to_us(options_.leg_timeout_s);
      if (!source_.done() && !timed_out) return;
      leg_started_us_.reset();
      resume(truth_now.pose);
    }
    if (!outcome.confidence || outcome.confidence->confident || !outcome.look_alikes ||
        outcome.look_alikes->rivals.empty()) {
      return;
    }
    std::vector<planning::PlaceHypothesis> places{{outcome.look_alikes->winner.pose, 1.0}};
    for (const slam::LookAlikePlace& p : outcome.look_alikes->rivals) places.push_back({p.pose, 1.0});
    const std::optional<planning::Viewpoint> v = planning::choose_viewpoint(map_, grid_, places, options_.viewpoint);
    if (!v) {
      ++no_viewpoint;
      return;
    }
    // The path in the robot's frame at the scan, put on the map where the robot truly was then.
    std::vector<Pose2> route;
    for (std::size_t i = 1; i < v->path_robot.size(); ++i) {
      const Point2& b = v->path_robot[i];
      const Point2& a = v->path_robot[i - 1];
      route.push_back(truth_at_scan.compose({b.x, b.y, std::atan2(b.y - a.y, b.x - a.x)}));
    }
    if (route.empty()) return;
    source_.replace_path(in_start_frame(start_, route));
    leg_started_us_ = truth_now.utime;
    ++legs;
    planned_m += v->path_length_m;
  }

  int legs = 0;
  int no_viewpoint = 0;
  double planned_m = 0.0;

 private:
  void resume(const Pose2& from) {
    const double length_m = 1.5 * options_.controller.limits.max_v_mps * options_.duration_s;
    std::vector<Pose2> route = random_route(map_, grid_, cells_, from, length_m, options_, rng_);
    if (route.empty()) route.push_back(from);
    source_.replace_path(in_start_frame(start_, route));
  }

  const OccupancyGrid& map_;
  const planning::DistanceGrid& grid_;
  const std::vector<CellIndex>& cells_;
  const GlobalLocalizationExperimentOptions& options_;
  Pose2 start_;
  RtrCommandSource& source_;
  Rng rng_;
  std::optional<TimestampUs> leg_started_us_;
};

// The cells a trial may start at (clear_cells); throws std::invalid_argument naming the world
// when there is none.
std::vector<CellIndex> start_cells(const planning::DistanceGrid& grid, const OccupancyGrid& map,
                                   const std::string& world_name, const GlobalLocalizationExperimentOptions& o) {
  std::vector<CellIndex> cells = clear_cells(grid, map, o.start_clearance_m);
  if (cells.empty()) {
    throw std::invalid_argument("global localization: " + world_name + " has no free cell " +
                                std::to_string(o.start_clearance_m) + " m clear of walls and unknown space");
  }
  return cells;
}

// A random start (into `start`) and the random route from it, long enough for the whole run, in
// the start frame (RTR's waypoints); the start alone when no goal is reachable (the robot stays).
std::vector<Pose2> draw_start_and_route(const OccupancyGrid& map, const planning::DistanceGrid& grid,
                                        const std::vector<CellIndex>& cells,
                                        const GlobalLocalizationExperimentOptions& o, Rng& rng, Pose2& start) {
  const Point2 p = random_point(cells, map, rng);
  start = {p.x, p.y, rng.uniform(-kPi, kPi)};
  const double speed_mps = o.controller.limits.max_v_mps;
  std::vector<Pose2> route = random_route(map, grid, cells, start, 1.5 * speed_mps * o.duration_s, o, rng);
  if (route.empty()) route.push_back(start);
  return in_start_frame(start, route);
}

// The measures after the first confident scan `first` (see GlobalLocalizationTrial).
void score_after_confidence(const std::vector<ScanRecord>& r, std::vector<ScanRecord>::const_iterator first,
                            const GlobalLocalizationExperimentOptions& o, GlobalLocalizationTrial& t) {
  auto within = [&](const ScanRecord& s) { return s.error_m <= o.tolerance_m && s.error_rad <= o.tolerance_rad; };
  t.confident_scan = first->scan;
  t.confident_time_s = first->t_s - r.front().t_s;
  t.error_at_confident_m = first->error_m;
  t.error_at_confident_rad = first->error_rad;
  t.correct_at_confident = within(*first);
  t.fit_at_confident = first->fit_fraction;
  t.min_fit_after = first->fit_fraction;
  t.stayed_correct = true;
  double sum2 = 0.0;
  for (auto it = first; it != r.end(); ++it) {
    t.stayed_correct = t.stayed_correct && within(*it);
    t.min_fit_after = std::min(t.min_fit_after, it->fit_fraction);
    t.max_error_after_m = std::max(t.max_error_after_m, it->error_m);
    t.max_error_after_rad = std::max(t.max_error_after_rad, it->error_rad);
    sum2 += it->error_m * it->error_m;
  }
  t.rms_error_after_m = std::sqrt(sum2 / static_cast<double>(r.end() - first));
  t.success = *t.confident_scan <= o.target_scans && t.stayed_correct;
  t.right_by_end = t.stayed_correct;
}

// A trial's measures from its scan records, scored against the truth within o.tolerance_*.
void score_scans(const std::vector<ScanRecord>& r, const GlobalLocalizationExperimentOptions& o,
                 GlobalLocalizationTrial& t) {
  auto within = [&](const ScanRecord& s) { return s.error_m <= o.tolerance_m && s.error_rad <= o.tolerance_rad; };
  for (const ScanRecord& s : r) {
    t.false_confident_scans += s.confident && !within(s);
    if (s.ambiguous && !t.ambiguous_scan) t.ambiguous_scan = s.scan;
    t.ambiguous_scans += s.ambiguous;
    t.max_places = std::max(t.max_places, s.places);
    t.searches += s.searched;
  }
  t.ambiguous_at_end = !r.empty() && r.back().ambiguous;
  for (std::size_t i = r.size(); i-- > 0;) {
    if (!within(r[i])) break;
    t.truth_converged_scan = r[i].scan;
  }
  const auto first = std::find_if(r.begin(), r.end(), [](const ScanRecord& s) { return s.confident; });
  if (first != r.end()) score_after_confidence(r, first, o, t);
}

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

GlobalLocalizationExperimentOptions default_global_localization_experiment() {
  GlobalLocalizationExperimentOptions o;
  slam::use_global_localization(o.slam);
  // botlab explore's gains: BotLab's kd 0.5 / kw 0.8 suit a 10 Hz pose, and with them the robot
  // spends its first seconds turning on the spot (here the controller runs on the 100 Hz truth).
  o.controller.kd = 1.5;
  o.controller.kw = 2.5;
  o.slam.ray_timing.mode = slam::RayTimingOptions::Mode::kLogged;  // the simulator stamps every ray
  return o;
}

GlobalLocalizationTrial run_global_localization_trial(const OccupancyGrid& map, const std::string& world_name,
                                                      int trial, uint64_t seed,
                                                      const GlobalLocalizationExperimentOptions& o,
                                                      const std::vector<SimObserver*>& observers, bool keep_records) {
  const planning::DistanceGrid grid(map);  // unknown cells are obstacles: starts and goals are in the known map
  const std::vector<CellIndex> cells = start_cells(grid, map, world_name, o);
  GlobalLocalizationTrial t;
  t.world = world_name;
  t.trial = trial;
  t.seed = seed;
  Rng rng(seed, "start_and_route");
  const std::vector<Pose2> route = draw_start_and_route(map, grid, cells, o, rng, t.start);

  SimOptions so;
  apply_noise_preset(o.noise, so);
  so.seed = seed;
  so.start_pose = t.start;
  RtrSourceOptions ro;
  ro.pose_source = RtrPoseSource::kTruePose;
  ro.start_pose = t.start;
  ro.controller = o.controller;
  RtrCommandSource source(route, ro);
  const World world(map);
  Simulation sim(world, so, source);
  for (SimObserver* obs : observers) sim.add_observer(*obs);
  sim.add_observer(source);

  slam::SlamOptions slam_options = o.slam;
  slam_options.seed = seed;
  slam::SlamCore core(slam_options, map);
  LocalizationObserver loc(core, o);
  Disambiguator disambiguator(map, grid, cells, o, t.start, source, seed);
  if (o.disambiguate) {
    loc.on_outcome = [&disambiguator](const slam::ScanOutcome& out, const Pose2& at_scan, const StampedPose2& now) {
      disambiguator.on_outcome(out, at_scan, now);
    };
  }
  sim.add_observer(loc);
  sim.run_until(seconds_to_us(o.duration_s));
  loc.finish();

  t.disambiguation_legs = disambiguator.legs;
  t.no_viewpoint = disambiguator.no_viewpoint;
  t.disambiguation_m = disambiguator.planned_m;
  t.scans = static_cast<int>(loc.records.size());
  t.cpu_s = loc.cpu_s;
  t.driven_m = loc.driven_m();
  t.collisions = sim.stats().collisions;
  t.max_particles = loc.max_particles;
  t.final_particles = loc.records.empty() ? 0 : loc.records.back().particles;
  t.confidence_losses = loc.confidence_losses;
  score_scans(loc.records, o, t);
  if (keep_records) t.records = loc.records;
  return t;
}

GlobalLocalizationWorldSummary summarize(const std::string& world, const std::vector<GlobalLocalizationTrial>& trials,
                                         int target_scans) {
  GlobalLocalizationWorldSummary s;
  s.world = world;
  std::vector<double> scans, rms;
  double cpu = 0.0;
  long total_scans = 0;
  for (const GlobalLocalizationTrial& t : trials) {
    ++s.trials;
    s.successes += t.success;
    s.false_confidence_trials += t.false_confident_scans > 0;
    s.ambiguous_trials += t.ambiguous_scan.has_value();
    s.ambiguous_at_end += t.ambiguous_at_end;
    s.right_by_end += t.right_by_end;
    s.disambiguation_legs += t.disambiguation_legs;
    s.trials_with_legs += t.disambiguation_legs > 0;
    cpu += t.cpu_s;
    total_scans += t.scans;
    if (!t.confident_scan) continue;
    ++s.confident;
    s.within_target += *t.confident_scan <= target_scans;
    s.wrong_at_confidence += !t.correct_at_confident;
    scans.push_back(*t.confident_scan);
    rms.push_back(t.rms_error_after_m);
  }
  // botlab/common/statistics.hpp's percentiles; -1 when no trial became confident.
  s.scans_median = percentile(scans, 0.5).value_or(-1.0);
  s.scans_p95 = percentile(scans, 0.95).value_or(-1.0);
  s.scans_max = percentile(scans, 1.0).value_or(-1.0);
  s.rms_after_median_m = median(rms).value_or(-1.0);
  s.cpu_per_scan_ms = total_scans > 0 ? 1e3 * cpu / static_cast<double>(total_scans) : 0.0;
  return s;
}

GlobalLocalizationResult run_global_localization_experiment(const RunSetup& setup,
                                                            const GlobalLocalizationExperimentOptions& options) {
  if (options.disambiguate) options.viewpoint.check();  // once, naming the field
  GlobalLocalizationResult result;
  result.options = options;
  result.options.noise = setup.noise;
  for (std::size_t w = 0; w < options.world_paths.size(); ++w) {
    const OccupancyGrid map = read_map_file(options.world_paths[w]);
    const std::string name = stem_of(options.world_paths[w]);
    std::vector<GlobalLocalizationTrial> trials;
    for (int k = 0; k < options.trials_per_world; ++k) {
      const int i = options.first_trial + k;
      const uint64_t seed = setup.seed * 1000003ULL + w * 1000ULL + static_cast<uint64_t>(i);
      const bool main_run = w == 0 && k == 0;
      trials.push_back(run_global_localization_trial(map, name, i, seed, result.options,
                                                     main_run ? setup.observers : std::vector<SimObserver*>{},
                                                     k == 0 || options.all_records));
    }
    result.worlds.push_back(summarize(name, trials, options.target_scans));
    result.trials.insert(result.trials.end(), trials.begin(), trials.end());
  }
  result.all = summarize("all", result.trials, options.target_scans);
  return result;
}

namespace {

nlohmann::json to_json(const GlobalLocalizationWorldSummary& s) {
  auto rate = [&](int n) { return s.trials > 0 ? static_cast<double>(n) / s.trials : 0.0; };
  return {{"world", s.world},
          {"trials", s.trials},
          {"successes", s.successes},
          {"success_rate", rate(s.successes)},
          {"confident", s.confident},
          {"confident_within_target", s.within_target},
          {"false_confidence_trials", s.false_confidence_trials},
          {"wrong_at_confidence", s.wrong_at_confidence},
          {"ambiguous_trials", s.ambiguous_trials},
          {"ambiguous_at_end", s.ambiguous_at_end},
          {"right_by_end", s.right_by_end},
          {"right_by_end_rate", rate(s.right_by_end)},
          {"disambiguation_legs", s.disambiguation_legs},
          {"trials_with_disambiguation_legs", s.trials_with_legs},
          {"scans_to_confident", {{"median", s.scans_median}, {"p95", s.scans_p95}, {"max", s.scans_max}}},
          {"rms_error_after_confident_median_m", s.rms_after_median_m},
          {"slam_cpu_per_scan_ms", s.cpu_per_scan_ms}};
}

nlohmann::json to_json(const GlobalLocalizationTrial& t) {
  auto opt = [](const std::optional<int>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"world", t.world},
          {"trial", t.trial},
          {"seed", t.seed},
          {"start", {t.start.x, t.start.y, t.start.theta}},
          {"scans", t.scans},
          {"confident_scan", opt(t.confident_scan)},
          {"confident_time_s", t.confident_time_s},
          {"error_at_confident_m", t.error_at_confident_m},
          {"error_at_confident_rad", t.error_at_confident_rad},
          {"correct_at_confident", t.correct_at_confident},
          {"fit_at_confident", t.fit_at_confident},
          {"min_fit_after", t.min_fit_after},
          {"stayed_correct", t.stayed_correct},
          {"max_error_after_m", t.max_error_after_m},
          {"max_error_after_rad", t.max_error_after_rad},
          {"rms_error_after_m", t.rms_error_after_m},
          {"false_confident_scans", t.false_confident_scans},
          {"confidence_losses", t.confidence_losses},
          {"truth_converged_scan", opt(t.truth_converged_scan)},
          {"ambiguous_scan", opt(t.ambiguous_scan)},
          {"ambiguous_scans", t.ambiguous_scans},
          {"ambiguous_at_end", t.ambiguous_at_end},
          {"max_places", t.max_places},
          {"look_alike_searches", t.searches},
          {"disambiguation_legs", t.disambiguation_legs},
          {"no_viewpoint", t.no_viewpoint},
          {"disambiguation_planned_m", t.disambiguation_m},
          {"right_by_end", t.right_by_end},
          {"success", t.success},
          {"max_particles", t.max_particles},
          {"final_particles", t.final_particles},
          {"driven_m", t.driven_m},
          {"collisions", t.collisions},
          {"slam_cpu_s", t.cpu_s}};
}

}  // namespace

nlohmann::json to_json(const GlobalLocalizationResult& result) {
  const GlobalLocalizationExperimentOptions& o = result.options;
  nlohmann::json j;
  j["worlds"] = nlohmann::json::array();
  for (const auto& w : result.worlds) j["worlds"].push_back(to_json(w));
  j["all"] = to_json(result.all);
  j["settings"] = {{"world_paths", o.world_paths},
                   {"trials_per_world", o.trials_per_world},
                   {"duration_s", o.duration_s},
                   {"target_scans", o.target_scans},
                   {"tolerance_m", o.tolerance_m},
                   {"tolerance_rad", o.tolerance_rad},
                   {"start_clearance_m", o.start_clearance_m},
                   {"initial_particles", o.slam.global.initial_particles},
                   {"num_particles", o.slam.filter.num_particles},
                   {"kld", o.slam.filter.kld.enabled},
                   {"kld_max_particles", o.slam.filter.kld.max_particles},
                   {"augmented_mcl", o.slam.filter.augmented.enabled},
                   {"likelihood_scale", o.slam.sensor.log_likelihood_scale},
                   {"ray_stride", o.slam.sensor.ray_stride},
                   {"gyro", o.gyro},
                   {"disambiguate", o.disambiguate}};
  j["trials"] = nlohmann::json::array();
  for (const auto& t : result.trials) j["trials"].push_back(to_json(t));
  return j;
}

namespace {

// The index of the trial's world in result.worlds (as a CSV number).
double world_index(const GlobalLocalizationResult& result, const GlobalLocalizationTrial& t) {
  const auto it = std::find_if(result.worlds.begin(), result.worlds.end(),
                               [&](const GlobalLocalizationWorldSummary& w) { return w.world == t.world; });
  return static_cast<double>(it - result.worlds.begin());
}

// One row per trial.
CsvTable trials_table(const GlobalLocalizationResult& result) {
  CsvTable trials({"world_index", "trial", "seed", "start_x", "start_y", "start_theta", "confident_scan",
                   "error_at_confident_m", "error_at_confident_rad", "stayed_correct", "max_error_after_m",
                   "rms_error_after_m", "false_confident_scans", "truth_converged_scan", "success", "max_particles"});
  for (const GlobalLocalizationTrial& t : result.trials) {
    trials.add({world_index(result, t), static_cast<double>(t.trial), static_cast<double>(t.seed), t.start.x, t.start.y,
                t.start.theta, t.confident_scan ? *t.confident_scan : -1.0, t.error_at_confident_m,
                t.error_at_confident_rad, t.stayed_correct ? 1.0 : 0.0, t.max_error_after_m, t.rms_error_after_m,
                static_cast<double>(t.false_confident_scans), t.truth_converged_scan ? *t.truth_converged_scan : -1.0,
                t.success ? 1.0 : 0.0, static_cast<double>(t.max_particles)});
  }
  return trials;
}

// One row per kept scan record of every trial.
CsvTable scans_table(const GlobalLocalizationResult& result) {
  CsvTable scans({"world_index",
                  "trial",
                  "scan",
                  "t_s",
                  "error_m",
                  "error_rad",
                  "confident",
                  "near_position_std_m",
                  "near_heading_std_rad",
                  "weight_near",
                  "fit_fraction",
                  "particles",
                  "hypotheses",
                  "mode_weight",
                  "ambiguous",
                  "places",
                  "searched",
                  "winner_score",
                  "rival_score",
                  "rival_x",
                  "rival_y",
                  "rival_theta",
                  "rival_error_m"});
  for (const GlobalLocalizationTrial& t : result.trials) {
    const double w = world_index(result, t);
    for (const ScanRecord& r : t.records) {
      scans.add({w,
                 static_cast<double>(t.trial),
                 static_cast<double>(r.scan),
                 r.t_s,
                 r.error_m,
                 r.error_rad,
                 r.confident ? 1.0 : 0.0,
                 std::isfinite(r.position_std_m) ? r.position_std_m : -1.0,
                 std::isfinite(r.heading_std_rad) ? r.heading_std_rad : -1.0,
                 r.weight_near,
                 r.fit_fraction,
                 static_cast<double>(r.particles),
                 static_cast<double>(r.hypotheses),
                 r.mode_weight,
                 r.ambiguous ? 1.0 : 0.0,
                 static_cast<double>(r.places),
                 r.searched ? 1.0 : 0.0,
                 r.winner_score,
                 r.rival_score,
                 r.rival.x,
                 r.rival.y,
                 r.rival.theta,
                 r.rival_error_m});
    }
  }
  return scans;
}

// The printed summary: the settings, then one line per world and one for all.
std::string summary_text(const GlobalLocalizationResult& result, const GlobalLocalizationExperimentOptions& options) {
  std::string summary = "global localization, " + std::to_string(options.trials_per_world) +
                        " random starts per world, " + "success = confident within " +
                        std::to_string(options.target_scans) + " scans and within " +
                        std::to_string(options.tolerance_m).substr(0, 4) + " m / " +
                        std::to_string(options.tolerance_rad).substr(0, 4) + " rad from then on:";
  std::vector<GlobalLocalizationWorldSummary> rows = result.worlds;
  rows.push_back(result.all);
  char line[480];
  for (const GlobalLocalizationWorldSummary& s : rows) {
    std::snprintf(line, sizeof line,
                  "\n  %-28s success %3d/%-3d (%.1f%%), confident %d, right by the end %d, false confidence %d, "
                  "ambiguous %d (at end %d), disambiguation legs %d (in %d trials); "
                  "scans to confident median %.1f p95 %.1f max %.0f; RMS after %.3f m; SLAM %.2f ms/scan",
                  s.world.c_str(), s.successes, s.trials, s.trials ? 100.0 * s.successes / s.trials : 0.0, s.confident,
                  s.right_by_end, s.false_confidence_trials, s.ambiguous_trials, s.ambiguous_at_end,
                  s.disambiguation_legs, s.trials_with_legs, s.scans_median, s.scans_p95, s.scans_max,
                  s.rms_after_median_m, s.cpu_per_scan_ms);
    summary += line;
  }
  return summary;
}

}  // namespace

ExperimentOutput global_localization_output(const RunSetup& setup, const GlobalLocalizationExperimentOptions& options) {
  const GlobalLocalizationResult result = run_global_localization_experiment(setup, options);
  ExperimentOutput out;
  out.numbers = to_json(result);
  out.tables.emplace_back("-trials", trials_table(result));
  out.tables.emplace_back("-scans", scans_table(result));
  out.summary = summary_text(result, options);
  out.claims_hold = !result.worlds.empty();
  for (const GlobalLocalizationWorldSummary& s : result.worlds) {
    out.claims_hold = out.claims_hold && s.successes >= 0.95 * s.trials;
  }
  return out;
}

}  // namespace botlab::sim::experiments
