#include "botlab/planning/astar_harness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "botlab/common/input_error.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/planning/clearance.hpp"

namespace botlab::planning {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_us(Clock::time_point since) {
  return std::chrono::duration<double, std::micro>(Clock::now() - since).count();
}

std::string point_text(Point2 p) {
  std::ostringstream out;
  out << '(' << p.x << ", " << p.y << ')';
  return out.str();
}

std::string cell_text(CellIndex c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

double path_length_m(const std::vector<Point2>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return length;
}

}  // namespace

Verdict judge_query(const OccupancyGrid& map, const DistanceGrid& grid, const PlanningQuery& query,
                    const PlanResult& result, double robot_radius_m) {
  const auto& path = result.waypoints;
  if (!query.path_should_exist) {
    if (!result.found()) return {true, std::string("no path (") + to_string(result.status) + "), as expected"};
    return {false, "a path of " + std::to_string(path.size()) + " waypoints was returned, none expected"};
  }
  if (!result.found()) return {false, std::string("no path returned (") + to_string(result.status) + ")"};
  if (path.size() < 2) return {false, "the path has fewer than 2 waypoints"};
  const GridFrame geometry = map.frame();
  if (geometry.world_to_cell(path.front()) != geometry.world_to_cell(query.start)) {
    return {false, "the path starts at " + point_text(path.front()) + ", outside the start cell"};
  }
  if (geometry.world_to_cell(path.back()) != geometry.world_to_cell(query.goal)) {
    return {false, "the path ends in cell " + cell_text(geometry.world_to_cell(path.back())) + ", not the goal cell " +
                       cell_text(geometry.world_to_cell(query.goal))};
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!waypoint_is_safe_botlab(map, path[i], robot_radius_m)) {
      return {false, "waypoint " + std::to_string(i) + " " + point_text(path[i]) +
                         " is within the robot radius of an occupied cell"};
    }
  }
  // Judged against the rule derived from the query, not from the planner's own bookkeeping.
  const Clearance rule = Clearance::for_endpoints(grid, robot_radius_m, query.start, query.goal);
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!rule.segment_is_clear(path[i - 1], path[i])) {
      return {false, "segment " + std::to_string(i - 1) + "-" + std::to_string(i) + " " + point_text(path[i - 1]) +
                         " -> " + point_text(path[i]) + " passes within the robot radius of an obstacle"};
    }
  }
  std::ostringstream reason;
  reason << "path found: " << path.size() << " waypoints, " << path_length_m(path) << " m";
  return {true, reason.str()};
}

std::size_t ProblemReport::queries_passed() const {
  return static_cast<std::size_t>(
      std::count_if(queries.begin(), queries.end(), [](const QueryReport& q) { return q.verdict.passed; }));
}

std::vector<std::string> find_problems(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + ": not a directory");
  }
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto& p = entry.path();
    if (p.extension() != ".map") continue;
    const std::string name = p.stem().string();
    if (std::filesystem::exists(dir / (name + "_poses.txt"))) names.push_back(name);
  }
  if (ec) throw std::runtime_error(dir.string() + ": " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

ProblemReport run_problem(const std::filesystem::path& dir, const std::string& name, const HarnessOptions& options) {
  if (options.repeats < 1) throw std::invalid_argument("HarnessOptions::repeats must be >= 1");
  AstarPlanner planner(options.astar);
  options.distance.check();
  const double radius_m = options.astar.robot_radius_m;

  ProblemReport report;
  report.name = name;
  report.map_file = dir / (name + ".map");
  report.poses_file = dir / (name + "_poses.txt");
  OccupancyGrid map;
  std::vector<PlanningQuery> queries;
  try {
    map = read_map_file(report.map_file.string());
    queries = read_poses_file(report.poses_file.string());
  } catch (const InputError& e) {
    report.input_error = e.what();
    return report;
  }

  const auto grid_start = Clock::now();
  DistanceGrid grid;
  try {
    grid = DistanceGrid(map, options.distance);
  } catch (const std::invalid_argument& e) {  // a map the planner cannot take (too wide)
    report.input_error = report.map_file.string() + ": " + e.what();
    return report;
  }
  report.distance_grid_us = elapsed_us(grid_start);
  planner.prepare(grid);

  for (std::size_t i = 0; i < queries.size(); ++i) {
    QueryReport q;
    q.index = static_cast<int>(i) + 1;
    q.query = queries[i];
    for (int r = 0; r < options.repeats; ++r) {
      const auto plan_start = Clock::now();
      q.result = planner.plan(grid, q.query.start, q.query.goal);
      const double us = elapsed_us(plan_start);
      q.plan_times_us.push_back(us);
      (q.result.found() ? report.success_times_us : report.failure_times_us).push_back(us);
    }
    q.verdict = judge_query(map, grid, q.query, q.result, radius_m);
    report.queries.push_back(std::move(q));
  }
  return report;
}

}  // namespace botlab::planning
