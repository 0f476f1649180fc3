#include "botlab/slam/loop_closure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>

namespace botlab::slam {

void FinalOptimizationOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("final optimization: ") + what);
  };
  require(passes >= 0 && passes <= 20, "passes must be in [0, 20]");
  require(search_radius_m > 0.0 && std::isfinite(search_radius_m), "search_radius_m must be positive");
  require(min_path_gap_m >= 0.0 && std::isfinite(min_path_gap_m), "min_path_gap_m must be >= 0");
  require(max_submaps_per_node >= 1, "max_submaps_per_node must be >= 1");
  require(node_spacing_m >= 0.0 && std::isfinite(node_spacing_m), "node_spacing_m must be >= 0");
  require(observed_radius_cells >= -1 && observed_radius_cells <= 100, "observed_radius_cells must be in [-1, 100]");
  require(covariance_inflation >= 1.0 && std::isfinite(covariance_inflation), "covariance_inflation must be >= 1");
  require(window_xy_m > 0.0 && std::isfinite(window_xy_m) && window_theta_rad > 0.0 && std::isfinite(window_theta_rad),
          "the window must be positive");
}

void LoopClosureOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("loop closure: ") + what);
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  require(non_negative(node_distance_m) && non_negative(node_angle_rad),
          "node_distance_m and node_angle_rad must be >= 0");
  require(positive(search_every_m), "search_every_m must be positive");
  require(closure_covariance_inflation >= 1.0 && std::isfinite(closure_covariance_inflation),
          "closure_covariance_inflation must be >= 1");
  require(positive(min_loop_path_m) && positive(search_radius_m) && positive(submap_path_m),
          "min_loop_path_m, search_radius_m and submap_path_m must be positive");
  require(positive(submap_stride_m) && submap_stride_m <= submap_path_m,
          "submap_stride_m must be positive and at most submap_path_m");
  require(non_negative(submap_max_change_m), "submap_max_change_m must be >= 0");
  require(non_negative(max_submap_cache_mb), "max_submap_cache_mb must be >= 0");
  require(submap_meters_per_cell >= 0.005 && submap_meters_per_cell <= 1.0,
          "submap_meters_per_cell must be in [0.005, 1] m");
  require(max_candidates >= 1, "max_candidates must be >= 1");
  require(positive(window_xy_m) && positive(window_theta_rad), "the closure window must be positive");
  require(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0, "min_inlier_fraction must be in [0, 1]");
  require(positive(max_rms_distance_m) && positive(max_xy_std_m),
          "max_rms_distance_m and max_xy_std_m must be positive");
  require(non_negative(redraw_min_shift_m), "redraw_min_shift_m must be >= 0");
  require(observed_radius_cells >= -1 && observed_radius_cells <= 100, "observed_radius_cells must be in [-1, 100]");
  require(non_negative(motion_xy_std_per_m) && non_negative(motion_theta_std_per_m) &&
              non_negative(motion_theta_std_per_rad),
          "motion_*_std_per_* must be >= 0");
  require(non_negative(front_end_jump_mahalanobis2), "front_end_jump_mahalanobis2 must be >= 0 (0: off)");
  graph.check();
  local.check();
  final_optimization.check();
  matcher.check();
}

namespace {

LoopClosureOptions checked(LoopClosureOptions o) {
  o.check();
  o.matcher.admit_window(o.window_xy_m, o.window_theta_rad);
  o.matcher.admit_window(o.final_optimization.window_xy_m, o.final_optimization.window_theta_rad);
  o.matcher.min_inlier_fraction = o.min_inlier_fraction;
  return o;
}

// The covariance of `motion` when no scan match measured it.
Eigen::Matrix3d motion_covariance(const LoopClosureOptions& o, const Pose2& motion) {
  const double trans = std::hypot(motion.x, motion.y), turn = std::abs(wrap_angle(motion.theta));
  const double xy = 0.01 + o.motion_xy_std_per_m * trans;
  const double theta = 0.005 + o.motion_theta_std_per_m * trans + o.motion_theta_std_per_rad * turn;
  return Eigen::Vector3d(xy * xy, xy * xy, theta * theta).asDiagonal();
}

// The sequential edge of a front-end step that jumped (LoopClosureOptions::
// front_end_jump_mahalanobis2): the odometry's translation with the motion covariance, the front
// end's heading change with its own variance. Nullopt when the step is within the bound.
std::optional<PoseGraphEdge> jump_edge(const LoopClosureOptions& o, const PoseGraphEdge& front_end,
                                       const Eigen::Matrix3d& front_end_covariance, const Pose2& odometry_motion) {
  if (o.front_end_jump_mahalanobis2 <= 0.0) return std::nullopt;
  const Eigen::Matrix3d motion = motion_covariance(o, odometry_motion);
  const Eigen::Vector2d difference(front_end.measurement.x - odometry_motion.x,
                                   front_end.measurement.y - odometry_motion.y);
  const Eigen::Matrix2d xy = motion.topLeftCorner<2, 2>();
  if (difference.dot(xy.inverse() * difference) <= o.front_end_jump_mahalanobis2) return std::nullopt;
  PoseGraphEdge edge = front_end;
  edge.measurement = Pose2{odometry_motion.x, odometry_motion.y, front_end.measurement.theta};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  covariance.topLeftCorner<2, 2>() = xy;
  covariance(2, 2) = front_end_covariance(2, 2);
  edge.information = information_of(covariance);
  return edge;
}

}  // namespace

LoopClosingBackend::LoopClosingBackend(LoopClosureOptions options, OccupancyMapperOptions mapper,
                                       SensorModelOptions sensor)
    : options_(checked(options)),
      mapper_options_(mapper),
      sensor_options_(sensor),
      closure_matcher_(options_.matcher),
      parallel_(options_.matcher.num_threads),
      graph_(options_.graph),
      local_(options_.local, mapper, sensor) {}

LoopClosingBackend::Result LoopClosingBackend::add_scan(const Pose2& pose, const ProjectedScan& robot_rays,
                                                        const std::vector<Point2>& endpoints,
                                                        const std::optional<Eigen::Matrix3d>& match_covariance,
                                                        const std::optional<Pose2>& odometry_pose) {
  Result result;
  const std::size_t last = graph_.size();
  // The front end's pose, in the graph's (possibly corrected) frame: the front end already
  // applies every correction it was given, so its poses are in the optimised frame.
  bool make_node = last == 0;
  if (!make_node) {
    const Pose2 motion = front_end_pose_.back().between(pose);
    make_node = std::hypot(motion.x, motion.y) >= options_.node_distance_m ||
                std::abs(wrap_angle(motion.theta)) >= options_.node_angle_rad;
  }
  if (!make_node) {
    scans_.push_back({last - 1, front_end_pose_.back().between(pose), robot_rays});
    local_.add_scan(graph_, pose, robot_rays);
    return result;
  }
  const std::size_t node = graph_.add_node(pose);
  ++counters_.nodes;
  result.new_node = true;
  first_scan_.push_back(scans_.size());
  scans_.push_back({node, Pose2{}, robot_rays});
  node_endpoints_.push_back(endpoints);
  const std::optional<Pose2> odometry_before = std::exchange(last_node_odometry_, odometry_pose);
  if (node == 0) {
    path_m_.push_back(0.0);
    front_end_pose_.push_back(pose);
    local_.add_node(graph_, node, 0.0, robot_rays, endpoints);
    return result;
  }
  const Pose2 motion = front_end_pose_.back().between(pose);
  path_m_.push_back(path_m_.back() + std::hypot(motion.x, motion.y));
  front_end_pose_.push_back(pose);
  PoseGraphEdge sequential;
  sequential.from = node - 1;
  sequential.to = node;
  sequential.measurement = graph_.pose(node - 1).between(pose);
  // The front end's match fixes the new pose against the map to within its covariance; the
  // relative motion's uncertainty is taken as that, in the previous node's frame.
  const Eigen::Matrix3d covariance = match_covariance
                                         ? rotated_covariance(*match_covariance, -graph_.pose(node - 1).theta)
                                         : motion_covariance(options_, sequential.measurement);
  sequential.information = information_of(covariance);
  if (odometry_pose && odometry_before) {
    if (const auto jumped = jump_edge(options_, sequential, covariance, odometry_before->between(*odometry_pose))) {
      sequential = *jumped;
      ++counters_.front_end_jumps;
    }
  }
  graph_.add_edge(sequential);
  for (const PoseGraphEdge& e : local_.add_node(graph_, node, path_m_.back(), robot_rays, endpoints)) {
    graph_.add_edge(e);
  }
  counters_.local_matches = local_.counters().matches;
  counters_.local_constraints = local_.counters().constraints;

  if (!options_.enabled || path_m_.back() - path_at_last_search_m_ < options_.search_every_m) return result;
  path_at_last_search_m_ = path_m_.back();
  ++counters_.searches;
  const std::optional<PoseGraphEdge> closure = find_closure(node, endpoints);
  if (!closure) return result;
  graph_.add_edge(*closure);
  ++counters_.closures;
  result.closed_loop = true;
  const Pose2 before = graph_.pose(node);
  const std::vector<Pose2> poses_before = graph_.poses();
  graph_.optimize();
  for (std::size_t k = 0; k < poses_before.size(); ++k) {
    result.max_node_shift_m = std::max(result.max_node_shift_m, distance(poses_before[k], graph_.pose(k)));
  }
  ++counters_.optimizations;
  result.correction = graph_.pose(node).compose(before.inverse());
  // The front end continues from the corrected pose: later nodes chain from it.
  front_end_pose_.back() = graph_.pose(node);
  return result;
}

std::optional<PoseGraphEdge> LoopClosingBackend::find_closure(std::size_t newest,
                                                              const std::vector<Point2>& endpoints) {
  const Pose2& current = graph_.pose(newest);
  std::vector<std::pair<double, std::size_t>> candidates;
  for (std::size_t j = 0; j < newest; ++j) {
    if (path_m_[newest] - path_m_[j] < options_.min_loop_path_m) break;  // path lengths only grow
    const double d = distance(graph_.pose(j), current);
    if (d <= options_.search_radius_m) candidates.emplace_back(d, j);
  }
  std::sort(candidates.begin(), candidates.end());
  // One candidate per stretch of path: the nearest node of each submap-length stretch.
  std::vector<std::size_t> chosen;
  for (const auto& [d, j] : candidates) {
    const bool near_chosen = std::any_of(chosen.begin(), chosen.end(), [&](std::size_t c) {
      return std::abs(path_m_[c] - path_m_[j]) < options_.submap_path_m;
    });
    if (!near_chosen) chosen.push_back(j);
    if (chosen.size() >= options_.max_candidates) break;
  }
  std::optional<PoseGraphEdge> best;
  double best_score = -std::numeric_limits<double>::infinity();
  std::vector<std::size_t> tried_centres;
  // The local maps' nodes end here (submap_excludes_recent_path), the same for every candidate.
  const double max_path_m = options_.submap_excludes_recent_path ? path_m_[newest] - options_.min_loop_path_m
                                                                 : std::numeric_limits<double>::infinity();
  for (std::size_t j : chosen) {
    const auto centre_index = static_cast<std::size_t>(std::floor(path_m_[j] / options_.submap_stride_m));
    if (std::find(tried_centres.begin(), tried_centres.end(), centre_index) != tried_centres.end()) continue;
    tried_centres.push_back(centre_index);
    ++counters_.candidates_tried;
    const Submap& submap = submap_at(centre_index, max_path_m);
    const std::optional<ClosureMatch> c =
        match_in_submap(submap, newest, endpoints, {options_.window_xy_m, options_.window_theta_rad},
                        options_.observed_radius_cells, options_.closure_covariance_inflation);
    if (!c || c->score <= best_score) continue;
    best_score = c->score;
    best = c->edge;
  }
  return best;
}

std::optional<LoopClosingBackend::ClosureMatch> LoopClosingBackend::match_in_submap(
    const Submap& submap, std::size_t node, const std::vector<Point2>& endpoints, const ScanMatchWindow& window,
    int observed_radius_cells, double covariance_inflation) const {
  // The node's pose in the submap's (anchor's) frame.
  const Pose2 guess = graph_.pose(submap.anchor).between(graph_.pose(node));
  // Only the endpoints that fall on the local map's observed part (near the guess: within the
  // window): the rest of what the scan sees is not in this map and would pull the match.
  const int radius_cells = observed_radius_cells;
  const std::vector<Point2> observed =
      radius_cells < 0
          ? endpoints
          : endpoints_on_observed_cells(submap.map, endpoints, guess, radius_cells, options_.matcher.min_endpoints);
  const ScanMatchResult m = closure_matcher_.match(submap.field, observed, guess, window);
  const bool good = m.usable && !m.degenerate && m.rms_distance_m <= options_.max_rms_distance_m &&
                    std::sqrt(std::max(m.covariance(0, 0), m.covariance(1, 1))) <= options_.max_xy_std_m;
  if (!good) return std::nullopt;
  ClosureMatch c;
  c.edge.from = submap.anchor;
  c.edge.to = node;
  c.edge.measurement = m.pose;  // in the anchor's frame, as is the match's covariance
  c.edge.information = information_of(m.covariance) / covariance_inflation;
  c.edge.loop_closure = true;
  c.score = m.search_log_likelihood;
  return c;
}

std::vector<std::size_t> LoopClosingBackend::final_centres(std::size_t node) const {
  const FinalOptimizationOptions& f = options_.final_optimization;
  const double stride = options_.submap_stride_m;
  // Per centre, the distance of its nearest node to `node`.
  std::vector<std::pair<double, std::size_t>> nearest;
  for (std::size_t j = 0; j < graph_.size(); ++j) {
    const double d = distance(graph_.pose(j), graph_.pose(node));
    if (d > f.search_radius_m) continue;
    const auto centre = static_cast<std::size_t>(std::floor(path_m_[j] / stride));
    const double centre_m = (static_cast<double>(centre) + 0.5) * stride;
    // The stretch [centre - submap_path_m, centre + submap_path_m] keeps its distance.
    if (std::abs(path_m_[node] - centre_m) < options_.submap_path_m + f.min_path_gap_m) continue;
    auto it = std::find_if(nearest.begin(), nearest.end(), [&](const auto& p) { return p.second == centre; });
    if (it == nearest.end()) {
      nearest.emplace_back(d, centre);
    } else {
      it->first = std::min(it->first, d);
    }
  }
  std::sort(nearest.begin(), nearest.end());
  std::vector<std::size_t> centres;
  for (std::size_t k = 0; k < nearest.size() && k < f.max_submaps_per_node; ++k) centres.push_back(nearest[k].second);
  return centres;
}

std::size_t LoopClosingBackend::final_pass(std::size_t online_edges, FinalOptimizationResult& result) {
  const FinalOptimizationOptions& f = options_.final_optimization;
  graph_.truncate_edges(online_edges);  // the previous pass's closures out
  // Every node's matches against the graph as the previous pass left it, then one optimisation.
  // Where nodes come denser than node_spacing_m of path, every few is matched.
  std::vector<std::size_t> nodes;
  double last_matched_path_m = -std::numeric_limits<double>::infinity();
  for (std::size_t node = 0; node < graph_.size(); ++node) {
    if (path_m_[node] - last_matched_path_m < f.node_spacing_m) continue;
    last_matched_path_m = path_m_[node];
    nodes.push_back(node);
  }
  std::vector<std::vector<std::size_t>> centres(nodes.size());
  parallel_.run(nodes.size(), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) centres[k] = final_centres(nodes[k]);
  });
  // The matches (node, centre) in node order; run a submap at a time, its nodes on every core
  // (each match reads the graph and the submap and writes only its own slot).
  struct Job {
    std::size_t node, centre;
    std::optional<ClosureMatch> match;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    for (std::size_t c : centres[k]) jobs.push_back({nodes[k], c, std::nullopt});
  }
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return jobs[a].centre < jobs[b].centre; });
  for (std::size_t first = 0; first < order.size();) {
    std::size_t last = first;
    while (last < order.size() && jobs[order[last]].centre == jobs[order[first]].centre) ++last;
    const Submap& submap = submap_at(jobs[order[first]].centre, std::numeric_limits<double>::infinity());
    parallel_.run(last - first, 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = first + begin; k < first + end; ++k) {
        Job& job = jobs[order[k]];
        job.match = match_in_submap(submap, job.node, node_endpoints_[job.node], {f.window_xy_m, f.window_theta_rad},
                                    f.observed_radius_cells, f.covariance_inflation);
      }
    });
    first = last;
  }
  result.matches += jobs.size();
  std::size_t closures = 0;
  for (const Job& job : jobs) {
    if (!job.match) continue;
    graph_.add_edge(job.match->edge);
    ++closures;
  }
  const std::vector<Pose2> before = graph_.poses();
  graph_.optimize();
  ++counters_.optimizations;
  for (std::size_t k = 0; k < before.size(); ++k) {
    result.max_node_shift_m = std::max(result.max_node_shift_m, distance(before[k], graph_.pose(k)));
  }
  return closures;
}

FinalOptimizationResult LoopClosingBackend::finish() {
  FinalOptimizationResult result;
  if (!options_.enabled || graph_.size() < 2) return result;
  const std::size_t online_edges = graph_.edges().size();
  for (int pass = 0; pass < options_.final_optimization.passes; ++pass) {
    result.closures = final_pass(online_edges, result);
  }
  counters_.final_matches = result.matches;
  counters_.final_closures = result.closures;
  return result;
}

namespace {
// How far `now` is from `then` for a submap's shape: the translation plus the move of a point
// 10 m away that the turn makes.
double pose_change_m(const Pose2& then, const Pose2& now) {
  return std::hypot(now.x - then.x, now.y - then.y) + 10.0 * std::abs(wrap_angle(now.theta - then.theta));
}
}  // namespace

bool LoopClosingBackend::still_valid(const Submap& submap) const {
  if (scan_end(submap.last_node) != submap.scan_end && !options_.local_maps_node_scans_only) return false;
  const Pose2& anchor = graph_.pose(submap.anchor);
  for (std::size_t k = submap.first_node; k <= submap.last_node; ++k) {
    if (pose_change_m(submap.relative[k - submap.first_node], anchor.between(graph_.pose(k))) >
        options_.submap_max_change_m) {
      return false;
    }
  }
  return true;
}

std::size_t LoopClosingBackend::scan_end(std::size_t node) const {
  return node + 1 < first_scan_.size() ? first_scan_[node + 1] : scans_.size();
}

SubmapNodes closure_submap_nodes(const std::vector<double>& path_m, std::size_t centre_index, double max_path_m,
                                 double submap_stride_m, double submap_path_m) {
  SubmapNodes nodes;
  const double centre_m = (static_cast<double>(centre_index) + 0.5) * submap_stride_m;
  // Path lengths only grow: the nodes form a contiguous range.
  const auto begin = std::lower_bound(path_m.begin(), path_m.end(), centre_m - submap_path_m);
  const auto end = std::upper_bound(begin, path_m.end(), std::min(centre_m + submap_path_m, max_path_m));
  if (begin >= end) return nodes;
  nodes.empty = false;
  nodes.first = static_cast<std::size_t>(begin - path_m.begin());
  nodes.last = static_cast<std::size_t>(end - path_m.begin()) - 1;
  nodes.anchor = nodes.first;
  for (std::size_t k = nodes.first; k <= nodes.last; ++k) {
    if (std::abs(path_m[k] - centre_m) < std::abs(path_m[nodes.anchor] - centre_m)) nodes.anchor = k;
  }
  return nodes;
}

const LoopClosingBackend::Submap& LoopClosingBackend::submap_at(std::size_t centre_index, double max_path_m) {
  ++submap_uses_;
  const SubmapNodes nodes =
      closure_submap_nodes(path_m_, centre_index, max_path_m, options_.submap_stride_m, options_.submap_path_m);
  // The candidate that chose this centre is one of its nodes.
  if (nodes.empty) throw std::logic_error("loop closure: no node near a submap centre");
  auto cached =
      std::find_if(submaps_.begin(), submaps_.end(), [&](const Submap& s) { return s.centre_index == centre_index; });
  if (cached != submaps_.end() && cached->first_node == nodes.first && cached->last_node == nodes.last &&
      still_valid(*cached)) {
    ++counters_.submaps_reused;
    cached->last_used = submap_uses_;
    return *cached;
  }
  if (cached != submaps_.end()) submaps_.erase(cached);
  Submap drawn = draw_submap(centre_index, nodes);
  drawn.last_used = submap_uses_;
  ++counters_.submaps_drawn;
  // Least recently used out until the new one fits (the new one is kept even when alone too big).
  const auto budget = static_cast<std::size_t>(options_.max_submap_cache_mb * 1024.0 * 1024.0);
  std::size_t total = drawn.bytes;
  for (const Submap& s : submaps_) total += s.bytes;
  while (total > budget && !submaps_.empty()) {
    auto oldest = std::min_element(submaps_.begin(), submaps_.end(),
                                   [](const Submap& a, const Submap& b) { return a.last_used < b.last_used; });
    total -= oldest->bytes;
    submaps_.erase(oldest);
  }
  submaps_.push_back(std::move(drawn));
  return submaps_.back();
}

LoopClosingBackend::Submap LoopClosingBackend::draw_submap(std::size_t centre_index, const SubmapNodes& nodes) const {
  Submap submap;
  submap.centre_index = centre_index;
  submap.first_node = nodes.first;
  submap.last_node = nodes.last;
  submap.anchor = nodes.anchor;
  submap.scan_end = scan_end(submap.last_node);
  const Pose2& anchor = graph_.pose(submap.anchor);
  Point2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}, hi{-lo.x, -lo.y};
  std::vector<std::vector<ScanRay>> per_scan;
  for (std::size_t k = submap.first_node; k <= submap.last_node; ++k) {
    submap.relative.push_back(anchor.between(graph_.pose(k)));
    const std::size_t end = options_.local_maps_node_scans_only ? first_scan_[k] + 1 : scan_end(k);
    for (std::size_t s = first_scan_[k]; s < end; ++s) {
      const ProjectedScan local = transform_scan(scans_[s].rays, submap.relative.back().compose(scans_[s].relative));
      const RayBounds b = ray_bounds(local.rays);
      lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y)};
      hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y)};
      per_scan.push_back(local.rays);
    }
  }
  const double cell = options_.submap_meters_per_cell;
  if (!per_scan.empty()) {
    submap.map = OccupancyGrid(1, 1, cell, {std::floor(lo.x / cell) * cell, std::floor(lo.y / cell) * cell});
    submap.map.grow_to_contain(lo, hi, 2.0 * cell, 20000);
    OccupancyMapper mapper(mapper_options_);
    for (const auto& scan : per_scan) mapper.update(submap.map, scan);
  }
  submap.field = LikelihoodField(sensor_options_);
  submap.field.rebuild(submap.map);
  // The grid, the field's two padded float tables and its mask.
  submap.bytes = submap.map.num_cells() * (sizeof(CellOdds) + 2 * sizeof(float) + 1) + sizeof(Submap);
  return submap;
}

void LoopClosingBackend::redraw(OccupancyGrid& map, int max_cells_per_side) const {
  std::fill(map.mutable_cells().begin(), map.mutable_cells().end(), CellOdds{0});
  OccupancyMapper mapper(mapper_options_);
  for (const StoredScan& s : scans_) {
    const ProjectedScan world = transform_scan(s.rays, graph_.pose(s.node).compose(s.relative));
    const RayBounds b = ray_bounds(world.rays);
    if (!world.rays.empty()) map.grow_to_contain(b.lo, b.hi, 0.0, max_cells_per_side);
    mapper.update(map, world.rays);
  }
}

std::vector<Pose2> LoopClosingBackend::scan_poses() const {
  std::vector<Pose2> poses;
  poses.reserve(scans_.size());
  for (const StoredScan& s : scans_) poses.push_back(graph_.pose(s.node).compose(s.relative));
  return poses;
}

}  // namespace botlab::slam
