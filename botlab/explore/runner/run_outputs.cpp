#include "botlab/explore/runner/run_outputs.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/statistics.hpp"

namespace botlab::explore {
namespace {

// p50 / p99 / max of a series [ms] (statistics.hpp's percentile rule); nulls when empty.
nlohmann::json spread_ms(const std::vector<double>& ms) {
  auto value = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"p50", value(percentile(ms, 0.5))},
          {"p99", value(percentile(ms, 0.99))},
          {"max", value(percentile(ms, 1.0))},
          {"count", ms.size()}};
}

// The map updates with the most CPU time, at most 10, slowest first: what the p99 is made of.
nlohmann::json slowest_cycles_json(const std::vector<ExplorerCycle>& cycles) {
  std::vector<std::size_t> order(cycles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::size_t n = std::min<std::size_t>(10, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                    [&](std::size_t a, std::size_t b) { return cycles[a].total_cpu_ms > cycles[b].total_cpu_ms; });
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const ExplorerCycle& c = cycles[order[k]];
    out.push_back({{"time_s", static_cast<double>(c.utime) * 1e-6},
                   {"total_cpu_ms", c.total_cpu_ms},
                   {"decide_cpu_ms", c.decide_cpu_ms},
                   {"wall_ms",
                    {{"holes", c.holes_ms},
                     {"distance_grid", c.distance_grid_ms},
                     {"frontiers", c.frontiers_ms},
                     {"cost_field", c.cost_field_ms},
                     {"targets", c.targets_ms},
                     {"astar", c.astar_ms},
                     {"total", c.total_ms}}},
                   {"changed_cells", c.changed_cells},
                   {"cost_field_cells", c.cost_field_cells},
                   {"flooded_cells", c.flooded_cells},
                   {"state", to_string(c.state)},
                   {"frontiers", c.frontiers}});
  }
  return out;
}

nlohmann::json timing_json(const ExploreReport& r) {
  const CycleStageSeries s = stage_series(r.cycles);
  std::vector<double> cells;  // per map update (not ms: the same spread)
  for (const ExplorerCycle& c : r.cycles) cells.push_back(static_cast<double>(c.cost_field_cells));
  return {{"explorer_cycle_ms",
           {{"map_in_and_holes", spread_ms(s.holes)},
            {"distance_grid", spread_ms(s.distance_grid)},
            {"frontiers", spread_ms(s.frontiers)},
            {"cost_field", spread_ms(s.cost_field)},
            {"targets_and_planning", spread_ms(s.targets)},
            {"of_which_astar", spread_ms(s.astar)},
            {"total", spread_ms(s.total)},
            {"total_cpu", spread_ms(s.total_cpu)},
            {"of_which_decide_cpu", spread_ms(s.decide_cpu)}}},
          {"slowest_cycles", slowest_cycles_json(r.cycles)},
          {"cost_field_cells_settled", spread_ms(cells)},
          {"slam_scan_ms", spread_ms(r.slam_scan_ms)}};
}

// Frontier count over time: every map update's frontiers (and frontier cells), at most one
// sample per simulated second.
nlohmann::json frontiers_over_time_json(const std::vector<ExplorerCycle>& cycles) {
  nlohmann::json series = nlohmann::json::array();
  double next_s = 0.0;
  for (const ExplorerCycle& cycle : cycles) {
    const double t = us_to_seconds(cycle.utime);
    if (t + 1e-9 < next_s) continue;
    series.push_back({t, cycle.frontiers, cycle.frontier_cells});
    next_s = t + 1.0;
  }
  return {{"columns", {"time_s", "frontiers", "frontier_cells"}}, {"samples", series}};
}

nlohmann::json counters_json(const ExplorerCounters& c) {
  return {{"map_updates", c.map_updates},
          {"pose_updates", c.pose_updates},
          {"paths_sent", c.paths_sent},
          {"targets_chosen", c.targets_chosen},
          {"targets_explored", c.targets_explored},
          {"targets_reached", c.targets_reached},
          {"targets_dropped", c.targets_dropped},
          {"replans_blocked", c.replans_blocked},
          {"planning_failures", c.planning_failures},
          {"paths_from_field", c.paths_from_field},
          {"home_plans", c.home_plans},
          {"home_fallback_plans", c.home_fallback_plans},
          {"narrow_targets", c.narrow_targets},
          {"tours_planned", c.tours_planned},
          {"targets_switched", c.targets_switched},
          {"frontier_cells_given_up", c.frontier_cells_given_up}};
}

}  // namespace

nlohmann::json report_to_json(const ExploreReport& r) {
  using nlohmann::json;
  json states = json::array();
  for (const StateTime& s : r.states) states.push_back({{"state", to_string(s.state)}, {"time_s", s.time_s}});
  json blacklist = json::array();
  for (const auto& e : r.blacklist) {
    blacklist.push_back({{"x", e.point.x}, {"y", e.point.y}, {"reason", e.reason}, {"time_s", us_to_seconds(e.utime)}});
  }
  const auto& a = r.agreement;
  json j;
  j["world"] = r.world_path;
  j["start"] = {r.start.x, r.start.y, r.start.theta};
  j["seed"] = r.seed;
  j["final_state"] = to_string(r.final_state);
  j["failure_reason"] = r.failure_reason;
  j["time_limit_reached"] = r.time_limit_reached;
  j["explored_fraction"] = r.coverage.fraction();
  j["world_closed"] = r.open_edge_cells == 0;
  j["open_edge_cells"] = r.open_edge_cells;
  j["reachable_cells"] = r.coverage.reachable_cells;
  j["explored_cells"] = r.coverage.explored_cells;
  j["map_agreement"] = a.agreement();
  j["map_agreement_cells"] = {{"known_in_both", a.known_in_both},
                              {"occupied_in_both", a.occupied_in_both},
                              {"free_in_both", a.free_in_both},
                              {"map_occupied_world_free", a.a_occupied_b_free},
                              {"map_free_world_occupied", a.a_free_b_occupied},
                              {"known_only_in_map", a.known_only_in_a},
                              {"known_only_in_world", a.known_only_in_b}};
  j["map_agreement_off_wall_faces"] = r.agreement_off_wall_faces.agreement();
  j["final_distance_to_home_m"] = r.final_distance_to_home_m;
  j["final_estimated_distance_to_home_m"] = r.final_estimated_distance_to_home_m;
  j["final_slam_error_m"] = r.final_slam_error_m;
  j["collisions"] = r.collisions;
  j["contact_steps"] = r.contact_steps;
  j["collision_events"] = json::array();
  for (const ExploreReport::CollisionRecord& e : r.collision_events) {
    json event = {{"time_s", e.time_s}, {"true_pose", {e.true_pose.x, e.true_pose.y, e.true_pose.theta}}};
    if (e.slam_pose) {
      event["slam_pose"] = {e.slam_pose->x, e.slam_pose->y, e.slam_pose->theta};
      event["slam_error_m"] = distance(*e.slam_pose, e.true_pose);
    }
    j["collision_events"].push_back(event);
  }
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["setup_wall_time_s"] = r.setup_wall_time_s;
  j["speedup"] = r.speedup();
  j["driven_m"] = r.driven_m;
  j["coverage_lower_bound_m"] = r.coverage_lower_bound_m;
  j["driven_over_lower_bound"] =
      r.coverage_lower_bound_m > 0.0 ? nlohmann::json(r.driven_m / r.coverage_lower_bound_m) : nlohmann::json(nullptr);
  j["coverage_geodesic_lower_bound_m"] = r.coverage_geodesic_lower_bound_m;
  j["driven_over_geodesic_lower_bound"] = r.coverage_geodesic_lower_bound_m > 0.0
                                              ? nlohmann::json(r.driven_m / r.coverage_geodesic_lower_bound_m)
                                              : nlohmann::json(nullptr);
  j["timing"] = timing_json(r);
  j["frontiers_over_time"] = frontiers_over_time_json(r.cycles);
  j["states"] = states;
  j["explorer"] = counters_json(r.explorer);
  j["blacklist"] = blacklist;
  j["frontiers_left"] = r.frontiers_left;
  j["unreachable_frontiers_left"] = r.unreachable_frontiers_left;
  j["scans_processed"] = r.scans_processed;
  j["paths_followed"] = r.paths_followed;
  j["log_messages"] = r.log_messages;
  j["targets"] = {{"explored_at_least_0.95", r.coverage.fraction() >= 0.95},
                  {"agreement_at_least_0.95", a.agreement() >= 0.95},
                  {"home_within_0.05_m", r.final_distance_to_home_m <= 0.05},
                  {"no_collision", r.collisions == 0},
                  {"at_least_20x_real_time", r.speedup() >= 20.0},
                  {"completed", r.final_state == ExplorationState::kCompleted}};
  return j;
}

void write_report_json(const ExploreReport& report, const std::string& path) {
  std::ofstream out(path);
  out << report_to_json(report).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

void write_run_image(const ExploreRunArtifacts& artifacts, const ExploreReport& report, const ExplorerOptions& explorer,
                     const std::string& path) {
  GridImageOptions o;
  o.pixels_per_cell = 4;
  const OccupancyGrid& map = artifacts.map;
  cv::Mat image = render_grid(map, o);
  const double px_per_m = o.pixels_per_cell / map.meters_per_cell();
  auto px = [&](Point2 p) { return world_to_pixel(map, p, o); };
  const cv::Scalar red(40, 40, 220), green(60, 170, 60), blue(220, 120, 30), magenta(200, 40, 200), cyan(200, 200, 40);
  for (const Frontier& f : artifacts.frontiers) {
    for (const CellIndex& c : f.cells) {
      const cv::Point centre = px(map.cell_center(c));
      const int h = o.pixels_per_cell / 2;
      cv::rectangle(image, {centre.x - h, centre.y - h}, {centre.x + h - 1, centre.y + h - 1}, red, cv::FILLED);
    }
  }
  auto polyline = [&](const std::vector<Point2>& points, const cv::Scalar& colour) {
    for (std::size_t i = 1; i < points.size(); ++i) {
      cv::line(image, px(points[i - 1]), px(points[i]), colour, 1, cv::LINE_AA);
    }
  };
  polyline(artifacts.slam_path, blue);
  polyline(artifacts.true_path, green);
  // The tour as driven: the frontier targets in the order chosen (orange).
  const cv::Scalar orange(0, 140, 255);
  for (std::size_t i = 0; i < artifacts.targets.size(); ++i) {
    if (i > 0) cv::line(image, px(artifacts.targets[i - 1]), px(artifacts.targets[i]), orange, 1, cv::LINE_AA);
    cv::circle(image, px(artifacts.targets[i]), 3, orange, cv::FILLED, cv::LINE_AA);
  }
  for (const auto& e : report.blacklist) {
    cv::circle(image, px(e.point), static_cast<int>(explorer.blacklist_radius_m * px_per_m), magenta, 1, cv::LINE_AA);
  }
  cv::circle(image, px({report.start.x, report.start.y}), static_cast<int>(0.1 * px_per_m), cyan, 2, cv::LINE_AA);
  for (const ExploreReport::CollisionRecord& e : report.collision_events) {  // red rings, 0.3 m
    cv::circle(image, px({e.true_pose.x, e.true_pose.y}), static_cast<int>(0.3 * px_per_m), red, 2, cv::LINE_AA);
  }
  write_png(image, path);
}

}  // namespace botlab::explore
