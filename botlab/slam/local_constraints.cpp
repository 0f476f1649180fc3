#include "botlab/slam/local_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace botlab::slam {

void LocalConstraintOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("local constraints: ") + what);
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  require(positive(submap_path_m), "submap_path_m must be positive");
  require(min_submap_nodes >= 1, "min_submap_nodes must be >= 1");
  require(submap_meters_per_cell >= 0.005 && submap_meters_per_cell <= 1.0,
          "submap_meters_per_cell must be in [0.005, 1] m");
  require(positive(window_xy_m) && positive(window_theta_rad), "window_xy_m and window_theta_rad must be positive");
  require(covariance_inflation >= 1.0 && std::isfinite(covariance_inflation), "covariance_inflation must be >= 1");
  require(observed_radius_cells >= -1 && observed_radius_cells <= 100, "observed_radius_cells must be in [-1, 100]");
  require(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0, "min_inlier_fraction must be in [0, 1]");
  matcher.check();
}

namespace {

LocalConstraintOptions checked(LocalConstraintOptions o) {
  o.check();
  o.matcher.admit_window(o.window_xy_m, o.window_theta_rad);
  o.matcher.correlation_inflation = o.covariance_inflation;
  o.matcher.min_inlier_fraction = o.min_inlier_fraction;
  return o;
}

}  // namespace

LocalConstraintBuilder::LocalConstraintBuilder(LocalConstraintOptions options, OccupancyMapperOptions mapper,
                                               SensorModelOptions sensor)
    : options_(checked(options)), mapper_options_(mapper), sensor_options_(sensor), matcher_(options_.matcher) {}

std::vector<PoseGraphEdge> LocalConstraintBuilder::add_node(const PoseGraph& graph, std::size_t node, double path_m,
                                                            const ProjectedScan& robot_rays,
                                                            const std::vector<Point2>& endpoints) {
  std::vector<PoseGraphEdge> edges;
  if (!options_.enabled) return edges;
  const Pose2& pose = graph.pose(node);
  for (Submap& s : submaps_) {
    if (s.nodes < options_.min_submap_nodes || !s.drawn) continue;
    refresh_field(s);
    ++counters_.matches;
    // The node's pose in the submap's (anchor's) frame, as the graph has it now.
    const Pose2 guess = graph.pose(s.anchor).between(pose);
    const std::vector<Point2> observed =
        options_.observed_radius_cells < 0
            ? endpoints
            : endpoints_on_observed_cells(s.map, endpoints, guess, options_.observed_radius_cells,
                                          options_.matcher.min_endpoints);
    const ScanMatchResult m =
        matcher_.match(s.field, observed, guess, {options_.window_xy_m, options_.window_theta_rad});
    if (!m.usable || (options_.skip_degenerate && m.degenerate) || m.inlier_fraction() < options_.min_inlier_fraction) {
      ++counters_.rejected;
      continue;
    }
    PoseGraphEdge e;
    e.from = s.anchor;
    e.to = node;
    e.measurement = options_.front_end_measurement ? guess : m.pose;  // in the anchor's frame, as the covariance
    e.information = information_of(m.covariance);
    edges.push_back(e);
    ++counters_.constraints;
  }
  // Full submaps retire; a new one starts every half submap of path (and at the first node).
  submaps_.erase(std::remove_if(submaps_.begin(), submaps_.end(),
                                [&](const Submap& s) { return path_m - s.start_path_m >= options_.submap_path_m; }),
                 submaps_.end());
  if (submaps_.empty() || path_m - submaps_.back().start_path_m >= 0.5 * options_.submap_path_m) {
    Submap s{node,
             path_m,
             0,
             OccupancyGrid{1, 1, options_.submap_meters_per_cell, {0.0, 0.0}},
             LikelihoodField(sensor_options_),
             OccupancyMapper(mapper_options_),
             {},
             false};
    submaps_.push_back(std::move(s));
    ++counters_.submaps;
  }
  for (Submap& s : submaps_) {
    ++s.nodes;
    insert(s, graph.pose(s.anchor), pose, robot_rays);
  }
  return edges;
}

void LocalConstraintBuilder::refresh_field(Submap& s) {
  if (!s.field.empty() && s.pending_flips.empty()) return;
  if (s.field.empty()) {
    s.field.rebuild(s.map);
    ++counters_.field_rebuilds;
  } else {
    counters_.field_rebuilds += s.field.update(s.map, s.pending_flips) == LikelihoodField::Update::kRebuilt;
  }
  s.pending_flips.clear();
}

std::optional<LocalConstraintBuilder::TrackingSubmap> LocalConstraintBuilder::tracking_submap(std::size_t min_nodes) {
  if (!options_.enabled || submaps_.empty()) return std::nullopt;
  Submap& s = submaps_.front();  // oldest first: the most path
  if (!s.drawn || s.nodes < std::max<std::size_t>(min_nodes, 1)) return std::nullopt;
  refresh_field(s);
  return TrackingSubmap{&s.map, &s.field, s.anchor};
}

void LocalConstraintBuilder::add_scan(const PoseGraph& graph, const Pose2& pose, const ProjectedScan& robot_rays) {
  if (!options_.enabled || options_.node_scans_only) return;
  for (Submap& s : submaps_) insert(s, graph.pose(s.anchor), pose, robot_rays);
}

void LocalConstraintBuilder::insert(Submap& submap, const Pose2& anchor_pose, const Pose2& pose,
                                    const ProjectedScan& robot_rays) {
  const ProjectedScan local = transform_scan(robot_rays, anchor_pose.between(pose));
  if (local.rays.empty()) return;
  const RayBounds b = ray_bounds(local.rays);
  const double cell = options_.submap_meters_per_cell;
  if (!submap.drawn) {
    submap.map = OccupancyGrid(1, 1, cell, {std::floor(b.lo.x / cell) * cell, std::floor(b.lo.y / cell) * cell});
    submap.drawn = true;
  }
  // A margin of 2 m: the next scans a few metres on rarely need another growth (a growth costs
  // the field a rebuild).
  if (submap.map.grow_to_contain(b.lo, b.hi, 2.0, 20000)) submap.field = LikelihoodField(sensor_options_);
  const MapUpdateStats stats = submap.mapper.update(submap.map, local.rays);
  if (!submap.field.empty()) {
    submap.pending_flips.insert(submap.pending_flips.end(), stats.state_flips.begin(), stats.state_flips.end());
  }
}

}  // namespace botlab::slam
