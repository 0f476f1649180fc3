#pragma once
// A* search (P. E. Hart, N. J. Nilsson and B. Raphael, "A Formal Basis for the Heuristic
// Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968) on the obstacle distance
// grid, as BotLab's planner: 8-connected, a cell is traversable when its distance to the nearest
// obstacle exceeds the robot radius (DistanceGrid::is_clear), and a diagonal move also needs both
// cells beside it traversable (no corner cutting past an obstacle). The start and goal cells are
// also traversable when the start / goal point itself is clear (Clearance::for_endpoints).
//
// Cost of a move: its length [m] (meters_per_cell, or sqrt(2) times it for a diagonal) plus,
// optionally, an obstacle cost for the cell entered (see AstarOptions). The heuristic is the
// octile distance [m] to the goal cell, times 1, the least cost per metre of any move: it is
// admissible and consistent, so the cell path returned has the least cost of all paths (to within
// 1e-9 cells of length, the resolution at which f values are compared). Comparing f on that
// grid makes the many mathematically equal f values of open space equal in fact, so the
// tie-break toward the larger g (then the lower cell index) takes effect: a search across open
// space expands about one cell per cell of path instead of the whole plateau of equal-cost
// paths. The result depends on nothing but the inputs.
//
// The world path starts at the exact start point, ends at the exact goal point (which lies in
// the goal cell), and in between passes through cell centres of the cell path, shortened by
// simplify_path. Every one of its segments is clear by the query's Clearance rule: the cell
// path's own segments are, by the traversability and corner rules, and simplification keeps only
// clear shortcuts.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/robot_model.hpp"
#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::planning {

class Clearance;

struct AstarOptions {
  // Robot radius [m]: a cell is traversable when its obstacle distance exceeds this (exact rule
  // of max_blocked_squared_cells). BotLab's astar_test uses 0.1 m, the footprint of
  // RobotModel. Must be finite and >= 0.
  double robot_radius_m = kMbotClassic.footprint_radius_m;

  // Obstacle cost, added for every cell entered whose obstacle distance d [m] is below
  // obstacle_cost_distance_m: obstacle_cost_weight_m * ((D - d) / D)^obstacle_cost_exponent with
  // D = obstacle_cost_distance_m. BotLab's (maxDistWithCost - d)^distanceCostExponent, normalised
  // so the weight is in metres of path length. The default weight 0 turns it off: paths are the
  // shortest ones. All three must be finite and >= 0 (D > 0 when the weight is positive).
  double obstacle_cost_weight_m = 0.0;
  double obstacle_cost_distance_m = 0.3;
  double obstacle_cost_exponent = 2.0;

  // Search limit: at most this many cells are expanded; then the search ends with
  // kSearchLimitReached. The default is no limit (a search never expands a cell twice, so it
  // ends after at most width * height expansions).
  std::size_t max_expansions = std::numeric_limits<std::size_t>::max();

  // Shortcut the cell path into few waypoints (simplify_path). Off: one waypoint per cell.
  bool simplify = true;

  // Shortcuts keep the cell path's clearance up to this distance [m] (0: off, BotLab's string
  // pulling, which needs only robot_radius_m and so pulls a path tight against every corner it
  // rounds). On, a shortcut replacing the cells i..j of the cell path is taken only when every
  // cell it touches is at least min(simplify_keep_clearance_m, the least obstacle distance of
  // cells i..j) from every obstacle (cell-centre distances, as DistanceGrid): the waypoints stay as
  // far from the walls as the search (with its obstacle cost) put the cell path. The explorer
  // sets it (issue 16: a path pulled to the 0.17 m radius left a 5 cm SLAM error no margin at a
  // door jamb). Must be finite and >= 0.
  double simplify_keep_clearance_m = 0.0;
};

enum class PlanStatus {
  kPathFound,
  kStartOutsideMap,  // the start point (or a non-finite coordinate) is not in the map
  kGoalOutsideMap,
  kStartNotTraversable,  // neither the start cell nor the start point is clear of obstacles
  kGoalNotTraversable,
  kNoPath,              // the search exhausted every cell reachable from the start
  kSearchLimitReached,  // max_expansions cells expanded without reaching the goal
};

// Stable lower-case names ("path_found", "start_outside_map", ...) for reports.
const char* to_string(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  // World path [m]: start, ..., goal; at least 2 points when a path is found, else empty.
  std::vector<Point2> waypoints;
  // The cell path from the start cell to the goal cell (empty unless a path is found).
  std::vector<CellIndex> cells;
  double cost_m = 0.0;         // cost of `cells` [m]: length plus obstacle costs
  std::size_t expansions = 0;  // cells expanded by the search

  bool found() const { return status == PlanStatus::kPathFound; }
};

class AstarPlanner {
 public:
  // Checks the options once; throws std::invalid_argument naming the bad one.
  explicit AstarPlanner(const AstarOptions& options = {});

  const AstarOptions& options() const { return options_; }

  // Plans from `start` to `goal` (world coordinates [m]) on `grid`. Expected failures are
  // returned as the status, never thrown. The planner keeps its search buffers between calls
  // (so it is not thread-safe; use one planner per thread); results do not depend on history.
  PlanResult plan(const DistanceGrid& grid, Point2 start, Point2 goal);

  // The result plan() gives for a cell path found elsewhere under the same rules (issue 16: the
  // explorer's path cost field, a Dijkstra search with exactly this planner's moves and costs,
  // holds a least-cost path to every cell it has settled, so no A* is needed for them): `cells`
  // runs from start's cell to goal's cell, each step an 8-neighbour move passable under
  // Clearance::for_endpoints(grid, robot radius, start, goal) without cutting corners; `cost_m`
  // is its cost. The waypoints are rebuilt and simplified as plan() does. Throws
  // std::invalid_argument when `cells` does not join the two cells by such moves.
  PlanResult path_through(const DistanceGrid& grid, Point2 start, Point2 goal, std::vector<CellIndex> cells,
                          double cost_m) const;

  // Sizes the search buffers for grids of this size, so the next plan() on such a grid does not
  // allocate (plan() does it itself when needed; this only moves the cost, e.g. out of timing).
  void prepare(const DistanceGrid& grid);

  // Cost [m] of entering a cell at obstacle distance distance_m (0 when the cost is off).
  double obstacle_cost_m(double distance_m) const;

 private:
  struct OpenEntry {  // 16 bytes: the heap moves many of these
    int64_t f_key;    // g + h in units of 1e-9 cells, rounded: the priority
    float h;          // tie-break only (larger g first); float suffices for that
    int32_t cell;
  };

  // The steps of plan(): check the query, search, rebuild the path.
  static std::optional<PlanStatus> check_in_map(const DistanceGrid& grid, Point2 start, Point2 goal);
  static std::optional<PlanStatus> check_traversable(const DistanceGrid& grid, const Clearance& rule, Point2 start,
                                                     Point2 goal);
  void begin_search(const DistanceGrid& grid);
  PlanStatus search(const DistanceGrid& grid, const Clearance& rule, CellIndex start_cell, CellIndex goal_cell,
                    std::size_t& expansions);
  struct SearchSpace;
  void expand(const SearchSpace& space, const std::vector<float>& distances, int32_t cell);
  void rebuild_path(const DistanceGrid& grid, const Clearance& rule, Point2 start, Point2 goal,
                    PlanResult& result) const;
  // The waypoints of result.cells (the exact start, the cell centres between, the exact goal),
  // simplified as the options say.
  void rebuild_waypoints(const DistanceGrid& grid, const Clearance& rule, Point2 start, Point2 goal,
                         PlanResult& result) const;
  std::vector<Point2> simplify_keeping_clearance(const DistanceGrid& grid, const Clearance& rule,
                                                 const std::vector<CellIndex>& cells,
                                                 const std::vector<Point2>& chain) const;

  AstarOptions options_;
  std::vector<double> g_;         // best cost found so far [m], valid where seen_ == search_
  std::vector<int32_t> parent_;   // predecessor cell index, valid where seen_ == search_
  std::vector<uint32_t> seen_;    // search number at which g_/parent_ were last written
  std::vector<uint32_t> closed_;  // search number at which the cell was expanded
  std::vector<OpenEntry> open_;   // binary heap (lazy deletion)
  uint32_t search_ = 0;
  // obstacle_cost_m by squared obstacle distance [cells^2] below the cost distance (the grid's
  // distance is a function of it), filled on first use (NaN: not yet) for the grid's cell size:
  // the same values without a pow per move.
  std::vector<double> obstacle_cost_by_sq_;
  double table_meters_per_cell_ = 0.0;
  double entry_cost_m(const SearchSpace& space, const std::vector<float>& distances, std::size_t cell);
};

}  // namespace botlab::planning
