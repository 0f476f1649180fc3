#include "botlab/planning/disambiguation_viewpoint.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "botlab/planning/astar.hpp"
#include "botlab/planning/clearance.hpp"

namespace botlab::planning {

void ViewpointOptions::check() const {
  auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("viewpoint options: ") + field + " must be " + what);
  };
  require(std::isfinite(max_travel_m) && max_travel_m > 0.0, "max_travel_m", "finite and > 0");
  require(std::isfinite(min_travel_m) && min_travel_m >= 0.0 && min_travel_m < max_travel_m, "min_travel_m",
          "finite, >= 0 and below max_travel_m");
  require(std::isfinite(candidate_step_m) && candidate_step_m > 0.0, "candidate_step_m", "finite and > 0");
  require(std::isfinite(robot_radius_m) && robot_radius_m >= 0.0, "robot_radius_m", "finite and >= 0");
  require(rays >= 4, "rays", ">= 4");
  require(std::isfinite(max_range_m) && max_range_m > 0.0, "max_range_m", "finite and > 0");
  require(std::isfinite(range_difference_m) && range_difference_m > 0.0, "range_difference_m", "finite and > 0");
  require(std::isfinite(min_difference) && min_difference > 0.0 && min_difference <= 1.0, "min_difference",
          "in (0, 1]");
  require(std::isfinite(travel_cost_per_m) && travel_cost_per_m >= 0.0, "travel_cost_per_m", "finite and >= 0");
  require(max_places >= 2, "max_places", ">= 2");
}

std::vector<double> expected_ranges(const OccupancyGrid& map, const Pose2& pose, int rays, double max_range_m) {
  std::vector<double> ranges(static_cast<std::size_t>(std::max(rays, 0)), max_range_m);
  const double step_m = 0.5 * map.meters_per_cell();
  const Point2 origin = map.origin();
  const double inv_cell = 1.0 / map.meters_per_cell();
  for (int k = 0; k < rays; ++k) {
    const double heading = pose.theta + 2.0 * kPi * k / rays;
    const double dx = std::cos(heading), dy = std::sin(heading);
    for (double r = step_m; r < max_range_m; r += step_m) {
      const CellIndex c{static_cast<int>(std::floor((pose.x + r * dx - origin.x) * inv_cell)),
                        static_cast<int>(std::floor((pose.y + r * dy - origin.y) * inv_cell))};
      if (!map.contains(c)) break;  // left the map: nothing to hit
      if (map.log_odds(c) > 0) {
        ranges[static_cast<std::size_t>(k)] = r;
        break;
      }
    }
  }
  return ranges;
}

double range_difference(const std::vector<double>& a, const std::vector<double>& b, double threshold_m) {
  if (a.empty() || a.size() != b.size()) throw std::invalid_argument("range_difference: scans of different sizes");
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += std::abs(a[i] - b[i]) > threshold_m;
  return static_cast<double>(differ) / static_cast<double>(a.size());
}

double places_difference(const OccupancyGrid& map, const std::vector<PlaceHypothesis>& places, const Pose2& motion,
                         const ViewpointOptions& options) {
  std::vector<std::vector<double>> scans;
  scans.reserve(places.size());
  for (const PlaceHypothesis& p : places) {
    scans.push_back(expected_ranges(map, p.pose.compose(motion), options.rays, options.max_range_m));
  }
  double sum = 0.0, total = 0.0;
  for (std::size_t i = 0; i < places.size(); ++i) {
    for (std::size_t j = i + 1; j < places.size(); ++j) {
      const double w = places[i].weight * places[j].weight;
      sum += w * range_difference(scans[i], scans[j], options.range_difference_m);
      total += w;
    }
  }
  return total > 0.0 ? sum / total : 0.0;
}

namespace {

struct Candidate {
  CellIndex cell;
  double path_m = 0.0;
  double difference = 0.0;
  double value = 0.0;  // difference - travel cost
};

// Path lengths [m] from `start` over 8-connected cells clear of radius_m (no corner cutting),
// up to max_m (Dijkstra); +inf where not reached.
std::vector<double> travel_distances(const DistanceGrid& grid, CellIndex start, double radius_m, double max_m) {
  const int w = grid.width(), h = grid.height();
  std::vector<double> dist(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                           std::numeric_limits<double>::infinity());
  if (!grid.contains(start)) return dist;
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[grid.index(start)] = 0.0;
  open.push({0.0, grid.index(start)});
  const double cell = grid.meters_per_cell();
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const CellIndex c{static_cast<int>(i % static_cast<std::size_t>(w)),
                      static_cast<int>(i / static_cast<std::size_t>(w))};
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const CellIndex n{c.x + dx, c.y + dy};
        if (!grid.is_clear(n, radius_m)) continue;
        if (dx != 0 && dy != 0 &&
            (!grid.is_clear({c.x + dx, c.y}, radius_m) || !grid.is_clear({c.x, c.y + dy}, radius_m))) {
          continue;
        }
        const double nd = d + cell * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        const std::size_t ni = grid.index(n);
        if (nd > max_m || nd >= dist[ni]) continue;
        dist[ni] = nd;
        open.push({nd, ni});
      }
    }
  }
  return dist;
}

// Every reachable cell on the candidate lattice (a step of candidate_step_m) at least
// min_travel_m from `here` whose relative motion is clear at every place, scored by how the
// places' scans differ there; those that differ at least min_difference, best value first.
// `scored` counts the clear candidates scored.
std::vector<Candidate> score_candidates(const OccupancyGrid& map, const DistanceGrid& grid,
                                        const std::vector<PlaceHypothesis>& places, const ViewpointOptions& options,
                                        const std::vector<double>& dist, std::size_t& scored) {
  const Pose2& here = places.front().pose;
  const Pose2 to_robot = here.inverse();
  const int step = std::max(1, static_cast<int>(std::lround(options.candidate_step_m / grid.meters_per_cell())));
  std::vector<Candidate> candidates;
  for (int y = 0; y < grid.height(); y += step) {
    for (int x = 0; x < grid.width(); x += step) {
      const CellIndex c{x, y};
      const double d = dist[grid.index(c)];
      if (!std::isfinite(d)) continue;
      const Point2 p = grid.cell_center(c);
      if (std::hypot(p.x - here.x, p.y - here.y) < options.min_travel_m) continue;
      const Pose2 motion = to_robot.compose({p.x, p.y, here.theta});
      bool clear_everywhere = true;
      for (std::size_t k = 1; k < places.size() && clear_everywhere; ++k) {
        const Pose2 there = places[k].pose.compose(motion);
        clear_everywhere = point_is_clear(grid, {there.x, there.y}, options.robot_radius_m);
      }
      if (!clear_everywhere) continue;
      Candidate cand{c, d, places_difference(map, places, motion, options), 0.0};
      ++scored;
      if (cand.difference < options.min_difference) continue;
      cand.value = cand.difference - options.travel_cost_per_m * d;
      candidates.push_back(cand);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  return candidates;
}

// Whether a path given in the robot frame is clear when driven from every place but the first.
bool path_clear_at_other_places(const DistanceGrid& grid, const std::vector<PlaceHypothesis>& places,
                                const std::vector<Point2>& path_robot, double robot_radius_m) {
  for (std::size_t k = 1; k < places.size(); ++k) {
    std::vector<Point2> path_there;
    for (const Point2& p : path_robot) {
      const Pose2 q = places[k].pose.compose({p.x, p.y, 0.0});
      path_there.push_back({q.x, q.y});
    }
    if (!Clearance::for_endpoints(grid, robot_radius_m, path_there.front(), path_there.back())
             .path_is_clear(path_there)) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::optional<Viewpoint> choose_viewpoint(const OccupancyGrid& map, const DistanceGrid& grid,
                                          std::vector<PlaceHypothesis> places, const ViewpointOptions& options) {
  options.check();
  for (const PlaceHypothesis& p : places) {
    if (!(std::isfinite(p.weight) && p.weight > 0.0)) {
      throw std::invalid_argument("choose_viewpoint: place weights must be finite and > 0");
    }
  }
  if (places.size() < 2) return std::nullopt;
  std::stable_sort(places.begin(), places.end(),
                   [](const PlaceHypothesis& a, const PlaceHypothesis& b) { return a.weight > b.weight; });
  if (places.size() > static_cast<std::size_t>(options.max_places)) {
    places.resize(static_cast<std::size_t>(options.max_places));
  }
  const Pose2& here = places.front().pose;
  const Pose2 to_robot = here.inverse();
  const CellIndex start = grid.world_to_cell({here.x, here.y});
  const std::vector<double> dist = travel_distances(grid, start, options.robot_radius_m, options.max_travel_m);

  Viewpoint result;
  result.difference_here = places_difference(map, places, Pose2{}, options);
  const std::vector<Candidate> candidates = score_candidates(map, grid, places, options, dist, result.candidates);

  AstarOptions astar;
  astar.robot_radius_m = options.robot_radius_m;
  AstarPlanner planner(astar);
  constexpr std::size_t kMaxPlans = 16;  // candidates whose paths are tried, best first
  for (std::size_t i = 0; i < candidates.size() && i < kMaxPlans; ++i) {
    const Candidate& cand = candidates[i];
    const PlanResult plan = planner.plan(grid, {here.x, here.y}, grid.cell_center(cand.cell));
    if (!plan.found()) continue;
    std::vector<Point2> path_robot;
    for (const Point2& p : plan.waypoints) {
      const Pose2 q = to_robot.compose({p.x, p.y, 0.0});
      path_robot.push_back({q.x, q.y});
    }
    if (!path_clear_at_other_places(grid, places, path_robot, options.robot_radius_m)) continue;
    const Point2 goal = grid.cell_center(cand.cell);
    result.motion = to_robot.compose({goal.x, goal.y, here.theta});
    result.path_robot = std::move(path_robot);
    result.difference = cand.difference;
    result.path_length_m = 0.0;
    for (std::size_t k = 1; k < result.path_robot.size(); ++k) {
      result.path_length_m += std::hypot(result.path_robot[k].x - result.path_robot[k - 1].x,
                                         result.path_robot[k].y - result.path_robot[k - 1].y);
    }
    return result;
  }
  return std::nullopt;
}

}  // namespace botlab::planning
