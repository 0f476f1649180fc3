#pragma once
// The BotLab A* test harness (astar_test) as a library: find the NAME.map / NAME_poses.txt
// problems of a folder, plan every query, judge each result and time each plan.
//
// A query passes (the data README's rule, i.e. BotLab's astar_test, made stricter):
//   - path expected: a path of at least 2 waypoints is returned, it starts in the start cell and
//     ends in the goal cell, every waypoint is safe by BotLab's rule (no occupied cell closer than
//     the radius to its cell, waypoint_is_safe_botlab) and, stricter, every segment is clear
//     (Clearance::for_endpoints(query) .segment_is_clear);
//   - no path expected: no path is returned (any failure status).
// A problem whose map or poses file cannot be read or is malformed is reported with the
// InputError text ("FILE:LINE: message") and no query of it is run.
#include <filesystem>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/distance_grid.hpp"
#include "botlab/planning/poses_file.hpp"

namespace botlab::planning {

struct HarnessOptions {
  // Planner options; robot_radius_m is also the radius the results are judged with
  // (BotLab's harness: 0.1 m). Other fields keep the AstarOptions defaults.
  AstarOptions astar;
  DistanceGridOptions distance;
  int repeats = 1;  // plans per query (>= 1); every plan is timed, the last one is judged
};

struct Verdict {
  bool passed = false;
  std::string reason;  // what was found, or why it failed
};

// Judges one planner result by the rule above.
Verdict judge_query(const OccupancyGrid& map, const DistanceGrid& grid, const PlanningQuery& query,
                    const PlanResult& result, double robot_radius_m);

struct QueryReport {
  int index = 0;  // 1-based within the poses file
  PlanningQuery query;
  PlanResult result;  // of the last repeat
  Verdict verdict;
  std::vector<double> plan_times_us;  // one per repeat
};

struct ProblemReport {
  std::string name;
  std::filesystem::path map_file;
  std::filesystem::path poses_file;
  std::string input_error;  // non-empty: the problem could not be run
  double distance_grid_us = 0.0;
  std::vector<QueryReport> queries;
  std::vector<double> success_times_us;  // plans that returned a path
  std::vector<double> failure_times_us;  // plans that returned none

  bool has_input_error() const { return !input_error.empty(); }
  std::size_t queries_passed() const;
  bool passed() const { return !has_input_error() && queries_passed() == queries.size(); }
};

// NAMEs of the NAME.map files in `dir` that have a NAME_poses.txt beside them, sorted. Throws
// std::runtime_error when `dir` is not a readable directory.
std::vector<std::string> find_problems(const std::filesystem::path& dir);

// Runs one problem. Never throws for bad input files (they become input_error); throws
// std::invalid_argument for bad options.
ProblemReport run_problem(const std::filesystem::path& dir, const std::string& name, const HarnessOptions& options);

}  // namespace botlab::planning
