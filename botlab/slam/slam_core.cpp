#include "botlab/slam/slam_core.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "botlab/common/statistics.hpp"

namespace botlab::slam {

const char* mode_name(SlamMode mode) {
  switch (mode) {
    case SlamMode::kFullSlam: return "full-slam";
    case SlamMode::kMappingOnly: return "mapping-only";
    case SlamMode::kActionOnly: return "action-only";
    case SlamMode::kLocalizationOnly: return "localization-only";
  }
  return "unknown";
}

void SlamOptions::check() const {
  if (map.width_cells < 1 || map.height_cells < 1 || map.width_cells > 20000 || map.height_cells > 20000) {
    throw std::invalid_argument("slam: map size must be 1..20000 cells a side");
  }
  if (!(map.meters_per_cell > 0.0) || !std::isfinite(map.meters_per_cell)) {
    throw std::invalid_argument("slam: map meters_per_cell must be positive");
  }
  for (double v : {initial_x_std_m, initial_y_std_m, initial_theta_std_rad}) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument("slam: initial spread must be >= 0");
  }
  if (!(map_period_s >= 0.0) || !(max_wait_s >= 0.0)) {
    throw std::invalid_argument("slam: map_period_s and max_wait_s must be >= 0");
  }
  if (!(map_bytes_per_s >= 0.0) || !std::isfinite(map_bytes_per_s)) {
    throw std::invalid_argument("slam: map_bytes_per_s must be >= 0 (0: no budget)");
  }
  if (filter.augmented.enabled && mode != SlamMode::kLocalizationOnly) {
    throw std::invalid_argument("slam: augmented MCL needs a fixed map (localization only)");
  }
  if (initialize_over_free_space && mode != SlamMode::kLocalizationOnly) {
    throw std::invalid_argument("slam: spreading particles over free space needs localization only");
  }
  if (initialize_over_free_space) {
    global.check();
    hypotheses.check();
  }
  confidence.check();
  scan.check();
  mapper.check();
  action.check();
  sensor.check();
  filter.check();
  matching.check();
  growth.check();
  loop.check();
  auto_max_range.check();
  odometry.check();
  reference.check();
}

void ScanMatchingOptions::check() const {
  matcher.check();
  if (mapped_territory_radius_cells < -1 || mapped_territory_radius_cells > 100) {
    throw std::invalid_argument("slam: matching mapped_territory_radius_cells must be in [-1, 100]");
  }
  if (track_in_local_submap_nodes < 0 || track_in_local_submap_nodes > 1000) {
    throw std::invalid_argument("slam: matching track_in_local_submap_nodes must be in [0, 1000]");
  }
  if (!(window_sigmas > 0.0) || !std::isfinite(window_sigmas)) {
    throw std::invalid_argument("slam: matching window_sigmas must be positive");
  }
  if (!(prior_min_xy_std_m > 0.0) || !(prior_min_theta_std_rad > 0.0) || !std::isfinite(prior_min_xy_std_m) ||
      !std::isfinite(prior_min_theta_std_rad)) {
    throw std::invalid_argument("slam: matching prior floors must be positive");
  }
  if (!(sparse_scan_trans_m >= 0.0) || !(min_motion_trans_m >= 0.0) || !(min_motion_rot_rad >= 0.0)) {
    throw std::invalid_argument("slam: matching sparse_scan_trans_m and min_motion_* must be >= 0");
  }
  if (!(max_mahalanobis2 > 0.0)) throw std::invalid_argument("slam: matching max_mahalanobis2 must be positive");
  for (double v : {prior_xy_std_per_m, prior_theta_std_per_m, prior_theta_std_per_rad}) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument("slam: matching prior_*_std_per_* must be >= 0");
  }
}

void AutoMaxRangeOptions::check() const {
  if (!(quantile > 0.0 && quantile <= 1.0) || !(factor > 0.0) || !std::isfinite(factor) || !(min_m > 0.0) ||
      !(max_m >= min_m) || !std::isfinite(max_m)) {
    throw std::invalid_argument("slam: auto max range needs 0 < quantile <= 1, factor > 0, 0 < min_m <= max_m");
  }
  if (scans < 1) throw std::invalid_argument("slam: auto max range scans must be >= 1");
}

void MapGrowthOptions::check() const {
  if (!(min_outside_fraction >= 0.0 && min_outside_fraction < 1.0)) {
    throw std::invalid_argument("slam: growth min_outside_fraction must be in [0, 1)");
  }
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) throw std::invalid_argument("slam: growth margin_m must be >= 0");
  if (max_cells_per_side < 1 || max_cells_per_side > 20000) {
    throw std::invalid_argument("slam: growth max_cells_per_side must be in 1..20000");
  }
}

namespace {

SlamOptions checked(SlamOptions options) {
  options.check();
  options.mapper.obstacle_min_log_odds = options.sensor.occupied_min_log_odds;  // the field's obstacles
  // One thread count for the whole SLAM (--threads): the filter's, also the scan matchers'.
  for (ScanMatcherOptions* m : {&options.matching.matcher, &options.loop.matcher, &options.loop.local.matcher}) {
    m->num_threads = options.filter.num_threads;
  }
  return options;
}

}  // namespace

SlamCore::SlamCore(SlamOptions options, std::optional<OccupancyGrid> prior_map)
    : options_(checked(std::move(options))),
      mapper_(options_.mapper),
      action_model_(options_.action),
      sensor_model_(options_.sensor),
      matcher_(options_.matching.matcher),
      field_(options_.sensor),
      filter_(options_.filter, options_.seed),
      confidence_(options_.confidence),
      odometry_(options_.odometry),
      reference_(options_.reference),
      scan_filter_(options_.scan) {
  if (options_.mode == SlamMode::kLocalizationOnly) {
    if (!prior_map) throw std::invalid_argument("slam: localization only needs a map");
    map_ = std::move(*prior_map);
    field_.rebuild(map_);
    ++counters_.field_rebuilds;
    if (options_.filter.augmented.enabled || options_.initialize_over_free_space) {
      free_space_.emplace(map_, field_, options_.global.min_clearance_m);
      const FreeSpace& space = *free_space_;
      injector_ = space.sampler();
      if (options_.initialize_over_free_space) {
        Rng rng(options_.seed, "initial_spread");  // its own stream: the filter's draws are unchanged
        filter_.initialize_poses(
            space.spread(static_cast<std::size_t>(options_.global.initial_particles), options_.global.stratified, rng));
        hypotheses_.emplace(map_, field_, space, options_.hypotheses, options_.seed);
      }
    }
  } else if (options_.mode != SlamMode::kActionOnly) {
    const MapGeometry& g = options_.map;
    map_ = OccupancyGrid(g.width_cells, g.height_cells, g.meters_per_cell, g.origin);
  }
  if (options_.mode == SlamMode::kFullSlam) backend_.emplace(options_.loop, options_.mapper, options_.sensor);
  if (!options_.initialize_over_free_space) {
    filter_.initialize_gaussian(options_.initial_pose, options_.initial_x_std_m, options_.initial_y_std_m,
                                options_.initial_theta_std_rad);
  }
}

void SlamCore::respread() {
  // The current particles stay (if they were right, the next scans say so at once) beside a
  // fresh spread, every particle with the same weight.
  std::vector<Pose2> poses;
  for (const Particle& p : filter_.particles()) poses.push_back(p.pose);
  Rng rng(options_.seed, "respread", counters_.respreads);
  const std::vector<Pose2> fresh =
      free_space_->spread(static_cast<std::size_t>(options_.global.initial_particles), options_.global.stratified, rng);
  poses.insert(poses.end(), fresh.begin(), fresh.end());
  if (poses.size() > static_cast<std::size_t>(kMaxParticles)) poses.resize(static_cast<std::size_t>(kMaxParticles));
  filter_.initialize_poses(poses);
  ++counters_.respreads;
}

void use_global_localization(SlamOptions& options) {
  options.mode = SlamMode::kLocalizationOnly;
  options.initialize_over_free_space = true;
  options.filter.augmented.enabled = true;
  options.filter.kld.enabled = true;
  options.filter.kld.max_particles = std::max(options.filter.kld.max_particles, options.global.initial_particles);
}

SlamCore::MatchFrame SlamCore::match_frame() {
  MatchFrame frame{&map_, &field_, Pose2{}, Pose2{}};
  const int min_nodes = options_.matching.track_in_local_submap_nodes;
  if (min_nodes <= 0 || !backend_ || !sparse_scans_ || options_.mode != SlamMode::kFullSlam) return frame;
  const auto local = backend_->tracking_submap(static_cast<std::size_t>(min_nodes));
  if (!local || local->field->empty()) return frame;
  frame.map = local->map;
  frame.field = local->field;
  frame.from_frame = backend_->graph().pose(local->anchor);
  frame.to_frame = frame.from_frame.inverse();
  return frame;
}

std::optional<PoseGaussian> SlamCore::motion_prior(const OdometryMotion& motion, bool have_endpoints) {
  const ScanMatchingOptions& o = options_.matching;
  if (options_.mode != SlamMode::kFullSlam || !o.enabled) return std::nullopt;
  if (!sparse_scans_ && std::abs(motion.trans_m) >= o.sparse_scan_trans_m) {
    sparse_scans_ = true;
    counters_.sparse_from_scan = static_cast<int64_t>(counters_.scans_processed);
  }
  const bool still = std::abs(motion.trans_m) < o.min_motion_trans_m &&
                     std::abs(motion.rot1_rad) + std::abs(motion.rot2_rad) < o.min_motion_rot_rad;
  if (!sparse_scans_ || still || !have_endpoints || field_.empty()) return std::nullopt;
  PoseGaussian prior = particle_moments(filter_.particles(), o.prior_min_xy_std_m, o.prior_min_theta_std_rad);
  const double trans = std::abs(motion.trans_m), turn = std::abs(motion.rot1_rad) + std::abs(motion.rot2_rad);
  prior.covariance(0, 0) += std::pow(o.prior_xy_std_per_m * trans, 2);
  prior.covariance(1, 1) += std::pow(o.prior_xy_std_per_m * trans, 2);
  prior.covariance(2, 2) += std::pow(o.prior_theta_std_per_m * trans + o.prior_theta_std_per_rad * turn, 2);
  return prior;
}

ScanMatchResult SlamCore::match_in(const MatchFrame& frame, const std::vector<Point2>& endpoints,
                                   const PoseGaussian& prior) {
  const double sigmas = options_.matching.window_sigmas;
  const ScanMatchWindow window{sigmas * std::sqrt(std::max(prior.covariance(0, 0), prior.covariance(1, 1))),
                               sigmas * std::sqrt(prior.covariance(2, 2))};
  ScanMatchResult m = matcher_.match(*frame.field, endpoints, frame.to_frame.compose(prior.mean), window);
  ++counters_.scan_matches;
  if (frame.field != &field_) {  // back from the submap's frame into the map's
    m.pose = frame.from_frame.compose(m.pose).wrapped();
    m.search_pose = frame.from_frame.compose(m.search_pose).wrapped();
    m.covariance = rotated_covariance(m.covariance, frame.from_frame.theta);
  }
  return m;
}

std::optional<ScanMatchedProposal> SlamCore::propose(const PoseGaussian& prior, const ScanMatchResult& match) {
  if (!match.usable) return std::nullopt;
  counters_.scan_matches_degenerate += match.degenerate;
  ScanMatchedProposal proposal(prior, match.pose, match.covariance);
  if (proposal.match_mahalanobis2() > options_.matching.max_mahalanobis2) {
    ++counters_.scan_matches_rejected;
    return std::nullopt;
  }
  filter_.move_particles([&](const Pose2& p) { return proposal.move(p); });
  ++counters_.scan_matches_used;
  return proposal;
}

bool SlamCore::grow_map(const ProjectedScan& world_scan) {
  const MapGrowthOptions& g = options_.growth;
  if (!g.enabled || world_scan.rays.empty()) return false;
  std::size_t hits = 0, outside = 0;
  for (const ScanRay& r : world_scan.rays) {
    if (!r.hit) continue;
    ++hits;
    outside += !map_.contains(map_.world_to_cell(r.end));
  }
  if (outside == 0 || static_cast<double>(outside) <= g.min_outside_fraction * static_cast<double>(hits)) return false;
  const auto [lo, hi] = ray_bounds(world_scan.rays);
  const bool grew = map_.grow_to_contain(lo, hi, g.margin_m, g.max_cells_per_side).has_value();
  counters_.map_growths += grew;
  if (!map_.contains(map_.world_to_cell(lo)) || !map_.contains(map_.world_to_cell(hi))) ++counters_.scans_beyond_map;
  return grew;
}

const PoseHistory& SlamCore::pose_source() const {
  return options_.mode == SlamMode::kMappingOnly ? reference_ : odometry_;
}

std::vector<ScanOutcome> SlamCore::add_odometry(const StampedPose2& odometry) {
  odometry_.add(odometry);
  return drain(false);
}

std::vector<ScanOutcome> SlamCore::add_reference_pose(const StampedPose2& pose) {
  reference_.add(pose);
  return drain(false);
}

std::vector<ScanOutcome> SlamCore::add_scan(LidarScan scan) {
  ++counters_.scans_received;
  if (scan_problem(scan)) {
    ++counters_.scans_inconsistent;
    return {};
  }
  if (last_scan_utime_ && scan.utime <= *last_scan_utime_) {
    ++counters_.scans_out_of_order;
    return {};
  }
  scan_period_.add_scan(scan.utime);
  pool_max_range(scan);
  const std::optional<TimestampUs> previous_utime = last_scan_utime_;
  last_scan_utime_ = scan.utime;
  waiting_.push_back({std::move(scan), false, previous_utime});
  finalize_ray_times(false);
  return drain(false);
}

void SlamCore::pool_max_range(const LidarScan& scan) {
  const AutoMaxRangeOptions& a = options_.auto_max_range;
  if (!a.enabled || max_range_scans_ >= a.scans) return;
  ++max_range_scans_;
  for (float r : scan.ranges_m) {
    if (std::isfinite(r) && r >= options_.scan.min_range_m) max_range_pool_.push_back(r);
  }
  double chosen = a.min_m;
  if (const std::optional<double> range = percentile(max_range_pool_, a.quantile)) {
    chosen = std::clamp(a.factor * *range, a.min_m, a.max_m);
  }
  scan_filter_.max_range_m = std::max(chosen, scan_filter_.min_range_m + 0.01);
  if (max_range_scans_ >= a.scans) max_range_pool_ = {};
}

void SlamCore::finalize_ray_times(bool at_end) {
  using Mode = RayTimingOptions::Mode;
  for (WaitingScan& w : waiting_) {
    if (w.times_final) continue;
    switch (options_.ray_timing.mode) {
      case Mode::kLogged: w.times_final = true; break;
      case Mode::kSpreadOverPeriod: {
        // Each scan's ray times use the period before it; the first scan's, the period after it.
        const auto next = std::find_if(waiting_.begin(), waiting_.end(),
                                       [&](const WaitingScan& o) { return o.scan.utime > w.scan.utime; });
        TimestampUs period_us = 0;
        if (w.previous_utime) {
          period_us = w.scan.utime - *w.previous_utime;
        } else if (next != waiting_.end()) {
          period_us = next->scan.utime - w.scan.utime;
        } else if (!at_end) {
          return;  // the first scan waits for the second
        }
        assign_ray_times(w.scan, options_.ray_timing, period_us);
        w.times_final = true;
        break;
      }
      case Mode::kAuto: {
        // Decided at once from the arrivals so far (this scan's included): no scan waits.
        std::optional<TimestampUs> gap_us;
        if (w.previous_utime) gap_us = w.scan.utime - *w.previous_utime;
        const RayTimingChoice choice = apply_auto_ray_timing(w.scan, options_.ray_timing, scan_period_, gap_us);
        ++counters_.ray_timing[static_cast<std::size_t>(choice)];
        w.times_final = true;
        break;
      }
    }
  }
}

std::vector<ScanOutcome> SlamCore::finish() {
  finalize_ray_times(true);
  std::vector<ScanOutcome> outcomes = drain(true);
  if (backend_ && sparse_scans_) finish_pose_graph();
  return outcomes;
}

void SlamCore::finish_pose_graph() {
  const auto started = std::chrono::steady_clock::now();
  finish_pose_graph_steps();
  final_optimization_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
}

void SlamCore::finish_pose_graph_steps() {
  const std::size_t newest = backend_->graph().size() - 1;
  const Pose2 before = backend_->graph().pose(newest);
  const FinalOptimizationResult r = backend_->finish();
  if (r.matches == 0) return;
  filter_.transform_particles(backend_->graph().pose(newest).compose(before.inverse()));
  if (r.max_node_shift_m >= options_.loop.redraw_min_shift_m) redraw_from_graph();
}

void SlamCore::redraw_from_graph() {
  backend_->redraw(map_, options_.growth.max_cells_per_side);
  field_.rebuild(map_);
  ++counters_.field_rebuilds;
  ++counters_.map_redraws;
}

std::vector<ScanOutcome> SlamCore::drain(bool at_end) {
  std::vector<ScanOutcome> outcomes;
  const PoseHistory& source = pose_source();
  while (!waiting_.empty()) {
    if (!waiting_.front().times_final && !at_end) break;
    LidarScan& scan = waiting_.front().scan;
    const auto [first_ray, last_ray] = std::minmax_element(scan.ray_times_us.begin(), scan.ray_times_us.end());
    const TimestampUs first_us = std::min(*first_ray, scan.utime);
    const TimestampUs last_us = std::max(*last_ray, scan.utime);
    const bool covered = !source.empty() && source.newest_utime() >= last_us;
    const bool overdue = at_end || *last_scan_utime_ - scan.utime > seconds_to_us(options_.max_wait_s);
    if (!covered && !overdue) break;  // wait for more poses
    if (!source.empty() && source.earliest_utime() <= first_us && source.at(last_us)) {
      outcomes.push_back(process(scan));
    } else {
      ++counters_.scans_unpaired;
    }
    waiting_.pop_front();
  }
  return outcomes;
}

ScanOutcome SlamCore::process(LidarScan& scan) {
  const auto started = std::chrono::steady_clock::now();
  const PoseHistory& source = pose_source();
  const Pose2 source_pose = *source.at(scan.utime);
  const Pose2 to_scan_frame = source_pose.inverse();
  // Rays in the robot frame at the scan's utime, each from where the robot was at its own time.
  const ProjectedScan robot_rays = project_scan(scan, scan_filter_, [&](TimestampUs t) {
    const std::optional<Pose2> p = source.at(t);
    return to_scan_frame.compose(p ? *p : source_pose).compose(options_.lidar_pose);
  });
  counters_.rays += robot_rays.counts;

  ScanOutcome outcome;
  outcome.utime = scan.utime;
  outcome.pose = source_pose;
  if (options_.mode != SlamMode::kMappingOnly) localize(robot_rays, source_pose, outcome);
  last_source_pose_ = source_pose;
  outcome.loop_closed = backend_ && sparse_scans_ && add_to_pose_graph(scan.utime, robot_rays, outcome);
  if (!outcome.loop_closed && (options_.mode == SlamMode::kFullSlam || options_.mode == SlamMode::kMappingOnly)) {
    update_map(robot_rays, outcome.pose);
  }
  ++counters_.scans_processed;

  outcome.particles = options_.mode == SlamMode::kMappingOnly ? 0 : filter_.particles().size();
  const double map_interval = map_interval_s(options_.map_period_s, options_.map_bytes_per_s, map_.num_cells());
  if (has_map() && (!last_map_utime_ || scan.utime - *last_map_utime_ >= seconds_to_us(map_interval))) {
    outcome.map_due = true;
    last_map_utime_ = scan.utime;
  }
  outcome.update_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return outcome;
}

void SlamCore::localize(const ProjectedScan& robot_rays, const Pose2& source_pose, ScanOutcome& outcome) {
  OdometryMotion motion;
  if (last_source_pose_) {
    motion = decompose_motion(*last_source_pose_, source_pose, options_.action.min_trans_for_heading_m);
    filter_.predict(motion, action_model_);
  }
  const bool has_field = options_.mode != SlamMode::kActionOnly && counters_.field_rebuilds > 0;
  const std::vector<Point2> all_endpoints =
      has_field ? sensor_model_.select_endpoints(robot_rays) : std::vector<Point2>{};
  auto endpoints_in = [&](const MatchFrame& frame) {
    if (!sparse_scans_ || options_.mode != SlamMode::kFullSlam || options_.matching.mapped_territory_radius_cells < 0) {
      return all_endpoints;
    }
    return endpoints_on_observed_cells(*frame.map, all_endpoints, frame.to_frame.compose(filter_.estimate()),
                                       options_.matching.mapped_territory_radius_cells,
                                       options_.matching.matcher.min_endpoints);
  };
  MatchFrame frame{&map_, &field_, Pose2{}, Pose2{}};
  std::vector<Point2> endpoints = endpoints_in(frame);
  const std::optional<PoseGaussian> prior = motion_prior(motion, !endpoints.empty());
  std::optional<ScanMatchedProposal> proposal;
  if (prior) {
    const MatchFrame local = match_frame();  // the global map unless tracking in a local submap
    if (local.field != &field_) {
      frame = local;
      endpoints = endpoints_in(frame);
    }
    outcome.match = match_in(frame, endpoints, *prior);
    proposal = propose(*prior, *outcome.match);
  }
  if (!endpoints.empty()) weigh_particles(endpoints, proposal, frame);
  outcome.pose = filter_.estimate();
  std::size_t fitting = 0;             // endpoints within the confidence test's fit distance
  for (const Point2& p : endpoints) {  // the scan-to-map residual, before this scan's update
    const double d = field_.interpolated_distance_m(outcome.pose.transform(p));
    counters_.residual_sum_sq_m2 += d * d;
    ++counters_.residual_rays;
    fitting += d <= options_.confidence.fit_distance_m;
  }
  if (options_.mode == SlamMode::kLocalizationOnly && !endpoints.empty()) {
    track_global_localization(source_pose, endpoints, fitting, outcome);
  }
}

void SlamCore::weigh_particles(const std::vector<Point2>& endpoints, const std::optional<ScanMatchedProposal>& proposal,
                               const MatchFrame& frame) {
  const double normalizer = options_.sensor.log_likelihood_scale * static_cast<double>(endpoints.size());
  FilterUpdateControl control;  // global localization, until the filter is confident
  if (options_.initialize_over_free_space && !confidence_.status().confident) {
    control.min_effective_particles = options_.global.min_effective_particles;
    control.max_target_fraction = options_.global.max_ess_fraction;
    control.roughen_xy_m = options_.global.roughen_xy_m;
    control.roughen_theta_rad = options_.global.roughen_theta_rad;
  }
  const ParticleFilter::UpdateResult r = filter_.update(
      [&](const Pose2& pose) {
        const double correction = proposal ? proposal->log_weight_correction(pose) : 0.0;
        const Pose2 in_frame = frame.field == &field_ ? pose : frame.to_frame.compose(pose);
        return sensor_model_.log_weight(*frame.field, endpoints, in_frame) + correction;
      },
      normalizer, injector_ ? &*injector_ : nullptr, control);
  ++counters_.filter_updates;
  counters_.resamples += r.resampled;
  counters_.injected_particles += r.injected;
  counters_.degenerate_updates += r.degenerate;
}

void SlamCore::track_global_localization(const Pose2& source_pose, const std::vector<Point2>& endpoints,
                                         std::size_t fitting_endpoints, ScanOutcome& outcome) {
  PlaceCount count_places = [&] { return hypotheses_->count_places(field_); };
  if (hypotheses_) {
    hypotheses_->add_scan(source_pose, endpoints);
    if (!confidence_.status().confident) {
      outcome.hypotheses =
          hypotheses_->update(filter_.weighted_particles(), field_, endpoints, options_.confidence.fit_distance_m);
    }
  }
  const std::vector<PoseHypothesis>& hypotheses = outcome.hypotheses;
  outcome.confidence = confidence_.update(
      filter_.weighted_particles(), outcome.pose,
      static_cast<double>(fitting_endpoints) / static_cast<double>(endpoints.size()),
      hypotheses.empty() ? nullptr : &count_places, hypotheses.empty() ? nullptr : &hypotheses.front());
  if (outcome.confidence->searched) {
    outcome.look_alikes = hypotheses_->last_search();
    const std::vector<Pose2> with_rivals = hypotheses_->with_rivals(filter_.weighted_particles());
    if (!with_rivals.empty()) filter_.initialize_poses(with_rivals);
  }
  if (options_.initialize_over_free_space && options_.global.respread_when_lost &&
      (outcome.confidence->lost_confidence || outcome.confidence->mismatch)) {
    respread();
  }
}

bool SlamCore::add_to_pose_graph(TimestampUs utime, const ProjectedScan& robot_rays, ScanOutcome& outcome) {
  const std::vector<Point2> backend_endpoints = sensor_model_.select_endpoints(robot_rays);
  const std::optional<ScanMatchResult>& match = outcome.match;
  const std::optional<Eigen::Matrix3d> covariance =
      match && match->usable ? std::optional<Eigen::Matrix3d>(match->covariance) : std::nullopt;
  const LoopClosingBackend::Result r =
      backend_->add_scan(outcome.pose, robot_rays, backend_endpoints, covariance, last_source_pose_);
  backend_scan_utimes_.push_back(utime);
  if (!r.correction) return false;
  // The frame moved: the particles follow it, the map is redrawn from the optimised graph
  // (this scan included).
  filter_.transform_particles(*r.correction);
  outcome.pose = r.correction->compose(outcome.pose).wrapped();
  ++counters_.loop_closures;
  if (r.max_node_shift_m < options_.loop.redraw_min_shift_m) return false;
  redraw_from_graph();
  return true;
}

void SlamCore::update_map(const ProjectedScan& robot_rays, const Pose2& estimate) {
  const ProjectedScan world_scan = transform_scan(robot_rays, estimate);
  const bool grew = grow_map(world_scan);
  const MapUpdateStats stats = mapper_.update(map_, world_scan.rays);
  if (options_.mode != SlamMode::kFullSlam) return;
  if (grew) {
    field_.rebuild(map_);
    field_flips_.clear();
    ++counters_.field_rebuilds;
    return;
  }
  // The field follows the map on the scans that change an obstacle, as it always has (or on
  // every scan that changes a cell, with field_follows_every_scan); the
  // state flips of scans that changed none (free cells only, which move observed faces)
  // wait for the next such scan, so the field is the whole rebuild's at the same scans.
  field_flips_.insert(field_flips_.end(), stats.state_flips.begin(), stats.state_flips.end());
  if (stats.obstacle_flips > 0 || (options_.field_follows_every_scan && !field_flips_.empty())) {
    const LikelihoodField::Update u = field_.update(map_, field_flips_);
    field_flips_.clear();
    counters_.field_rebuilds += u == LikelihoodField::Update::kRebuilt;
    counters_.field_tile_updates += u == LikelihoodField::Update::kTiles;
  }
}

std::vector<StampedPose2> SlamCore::optimized_trajectory() const {
  std::vector<StampedPose2> trajectory;
  if (!backend_) return trajectory;
  const std::vector<Pose2> poses = backend_->scan_poses();
  trajectory.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size() && i < backend_scan_utimes_.size(); ++i) {
    trajectory.push_back({backend_scan_utimes_[i], poses[i]});
  }
  return trajectory;
}

}  // namespace botlab::slam
