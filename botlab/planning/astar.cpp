#include "botlab/planning/astar.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include "botlab/planning/clearance.hpp"
#include "botlab/planning/grid_segment.hpp"
#include "botlab/planning/path_simplify.hpp"

namespace botlab::planning {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

struct Move {
  int dx;
  int dy;
  int side_a;  // for diagonals: the indices of the two axis moves beside it
  int side_b;
};
// Axis moves first (E, W, N, S), then diagonals (NE, NW, SE, SW); the order only affects which
// of several equal-cost paths is found, and it is fixed.
constexpr Move kMoves[8] = {{1, 0, -1, -1}, {-1, 0, -1, -1}, {0, 1, -1, -1}, {0, -1, -1, -1},
                            {1, 1, 0, 2},   {-1, 1, 1, 2},   {1, -1, 0, 3},  {-1, -1, 1, 3}};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("AstarOptions: " + what);
}

bool finite_point(Point2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPathFound: return "path_found";
    case PlanStatus::kStartOutsideMap: return "start_outside_map";
    case PlanStatus::kGoalOutsideMap: return "goal_outside_map";
    case PlanStatus::kStartNotTraversable: return "start_not_traversable";
    case PlanStatus::kGoalNotTraversable: return "goal_not_traversable";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kSearchLimitReached: return "search_limit_reached";
  }
  return "unknown";
}

AstarPlanner::AstarPlanner(const AstarOptions& options) : options_(options) {
  require(std::isfinite(options.robot_radius_m) && options.robot_radius_m >= 0.0,
          "robot_radius_m must be finite and >= 0");
  require(std::isfinite(options.obstacle_cost_weight_m) && options.obstacle_cost_weight_m >= 0.0,
          "obstacle_cost_weight_m must be finite and >= 0");
  require(std::isfinite(options.obstacle_cost_distance_m) && options.obstacle_cost_distance_m >= 0.0,
          "obstacle_cost_distance_m must be finite and >= 0");
  require(std::isfinite(options.obstacle_cost_exponent) && options.obstacle_cost_exponent >= 0.0,
          "obstacle_cost_exponent must be finite and >= 0");
  require(std::isfinite(options.simplify_keep_clearance_m) && options.simplify_keep_clearance_m >= 0.0,
          "simplify_keep_clearance_m must be finite and >= 0");
  require(options.obstacle_cost_weight_m == 0.0 || options.obstacle_cost_distance_m > 0.0,
          "obstacle_cost_distance_m must be > 0 when obstacle_cost_weight_m > 0");
}

double AstarPlanner::obstacle_cost_m(double distance_m) const {
  const double d_max = options_.obstacle_cost_distance_m;
  if (options_.obstacle_cost_weight_m == 0.0 || !(distance_m < d_max)) return 0.0;
  return options_.obstacle_cost_weight_m * std::pow((d_max - distance_m) / d_max, options_.obstacle_cost_exponent);
}

// Per-cell buffers are reused; a search number marks which entries belong to the current search,
// so nothing is cleared per call. At wrap-around (every 2^32 searches) they are reset.
void AstarPlanner::prepare(const DistanceGrid& grid) {
  const std::size_t num_cells = static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
  if (seen_.size() == num_cells) return;
  g_.assign(num_cells, 0.0);
  parent_.assign(num_cells, -1);
  seen_.assign(num_cells, 0);
  closed_.assign(num_cells, 0);
  open_.reserve(1024);
  search_ = 0;
}

// Checking the query. Outside the map (or not finite); throws for a grid too large for the
// search's int32 cell indices.
std::optional<PlanStatus> AstarPlanner::check_in_map(const DistanceGrid& grid, Point2 start, Point2 goal) {
  const std::size_t num_cells = static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
  if (num_cells > static_cast<std::size_t>(std::numeric_limits<int32_t>::max())) {
    throw std::invalid_argument("AstarPlanner: grid has more than 2^31 - 1 cells");
  }
  if (!finite_point(start) || !grid.contains(grid.world_to_cell(start))) return PlanStatus::kStartOutsideMap;
  if (!finite_point(goal) || !grid.contains(grid.world_to_cell(goal))) return PlanStatus::kGoalOutsideMap;
  return std::nullopt;
}

// ... and not traversable under the clearance rule.
std::optional<PlanStatus> AstarPlanner::check_traversable(const DistanceGrid& grid, const Clearance& rule, Point2 start,
                                                          Point2 goal) {
  if (!rule.is_passable(grid.world_to_cell(start))) return PlanStatus::kStartNotTraversable;
  if (!rule.is_passable(grid.world_to_cell(goal))) return PlanStatus::kGoalNotTraversable;
  return std::nullopt;
}

// What the search loop needs of the grid and the query: moves, step costs, passability and the
// octile heuristic to the goal cell.
struct AstarPlanner::SearchSpace {
  SearchSpace(const DistanceGrid& grid, const Clearance& rule, CellIndex goal)
      : w(grid.width()),
        h(grid.height()),
        m(grid.meters_per_cell()),
        diagonal_m(kSqrt2 * grid.meters_per_cell()),
        key_per_m(1.0e9 / grid.meters_per_cell()),
        goal_cell(goal),
        squared_cells(grid.all_squared_cells()),
        blocked(rule.max_blocked_squared_cells()) {
    const std::size_t num_cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    // Exempt endpoint cells (Clearance) are passable although not clear.
    exempt_a = rule.num_exempt() > 0 ? grid.index(rule.exempt_cell(0)) : num_cells;
    exempt_b = rule.num_exempt() > 1 ? grid.index(rule.exempt_cell(1)) : num_cells;
    const auto row = static_cast<std::ptrdiff_t>(w);
    const std::ptrdiff_t steps[8] = {1, -1, row, -row, row + 1, row - 1, 1 - row, -1 - row};
    std::copy(std::begin(steps), std::end(steps), offset);
  }
  CellIndex cell_of(int32_t i) const { return CellIndex{i % w, i / w}; }
  double heuristic(int x, int y) const {
    const int ax = std::abs(x - goal_cell.x);
    const int ay = std::abs(y - goal_cell.y);
    return m * (std::max(ax, ay) + (kSqrt2 - 1.0) * std::min(ax, ay));
  }
  bool passable(std::size_t i) const { return squared_cells[i] > blocked || i == exempt_a || i == exempt_b; }
  // f compared in units of 1e-9 cells (see the header); f < 1e9 cells for any supported map.
  int64_t f_key(double f_m) const {  // f_m >= 0: rounding by adding one half
    return static_cast<int64_t>(f_m * key_per_m + 0.5);
  }

  int w, h;
  double m, diagonal_m, key_per_m;
  CellIndex goal_cell;
  const std::vector<int64_t>& squared_cells;
  int64_t blocked;
  std::size_t exempt_a = 0, exempt_b = 0;
  std::ptrdiff_t offset[8] = {};
};

namespace {

// Heap order: the entry with the smallest f is on top; among equal f the smallest h (largest g,
// deepest), then the smallest cell index.
template <typename Entry>
bool worse(const Entry& a, const Entry& b) {
  if (a.f_key != b.f_key) return a.f_key > b.f_key;
  if (a.h != b.h) return a.h > b.h;
  return a.cell > b.cell;
}

}  // namespace

// Starts a search: buffers sized for the grid, a new search number, an empty open list.
void AstarPlanner::begin_search(const DistanceGrid& grid) {
  prepare(grid);
  if (options_.obstacle_cost_weight_m > 0.0 && table_meters_per_cell_ != grid.meters_per_cell()) {
    table_meters_per_cell_ = grid.meters_per_cell();
    const double cost_cells = options_.obstacle_cost_distance_m / grid.meters_per_cell();
    const double size = std::ceil(cost_cells * cost_cells) + 2.0;
    obstacle_cost_by_sq_.assign(size < 4096.0 ? static_cast<std::size_t>(size) : 0,
                                std::numeric_limits<double>::quiet_NaN());
  }
  if (++search_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    search_ = 1;
  }
  open_.clear();
}

PlanStatus AstarPlanner::search(const DistanceGrid& grid, const Clearance& rule, CellIndex start_cell,
                                CellIndex goal_cell, std::size_t& expansions) {
  begin_search(grid);
  const SearchSpace space(grid, rule, goal_cell);
  const auto start_index = static_cast<int32_t>(grid.index(start_cell));
  const auto goal_index = static_cast<int32_t>(grid.index(goal_cell));
  g_[static_cast<std::size_t>(start_index)] = 0.0;
  parent_[static_cast<std::size_t>(start_index)] = -1;
  seen_[static_cast<std::size_t>(start_index)] = search_;
  const double h0 = space.heuristic(start_cell.x, start_cell.y);
  open_.push_back({space.f_key(h0), static_cast<float>(h0), start_index});
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), worse<OpenEntry>);
    const OpenEntry top = open_.back();
    open_.pop_back();
    const auto ti = static_cast<std::size_t>(top.cell);
    if (closed_[ti] == search_) continue;  // a stale entry of a cell already expanded
    if (top.cell == goal_index) return PlanStatus::kPathFound;
    if (expansions >= options_.max_expansions) return PlanStatus::kSearchLimitReached;
    closed_[ti] = search_;
    ++expansions;
    expand(space, grid.distances_m(), top.cell);
  }
  return PlanStatus::kNoPath;
}

// Pushes each passable neighbour of `cell` whose cost it improves onto the open list.
void AstarPlanner::expand(const SearchSpace& space, const std::vector<float>& distances, int32_t cell) {
  const auto ti = static_cast<std::size_t>(cell);
  const CellIndex c = space.cell_of(cell);
  const double g_here = g_[ti];
  // Which neighbours exist and are passable: axis ones first, diagonals from their sides.
  bool in_map[8];
  in_map[0] = c.x + 1 < space.w;
  in_map[1] = c.x > 0;
  in_map[2] = c.y + 1 < space.h;
  in_map[3] = c.y > 0;
  bool open_move[8];
  for (int k = 0; k < 4; ++k) {
    open_move[k] = in_map[k] && space.passable(ti + static_cast<std::size_t>(space.offset[k]));
  }
  for (int k = 4; k < 8; ++k) {
    const Move& mv = kMoves[k];
    open_move[k] =
        open_move[mv.side_a] && open_move[mv.side_b] && space.passable(ti + static_cast<std::size_t>(space.offset[k]));
  }
  const bool with_obstacle_cost = options_.obstacle_cost_weight_m > 0.0;
  for (int k = 0; k < 8; ++k) {
    if (!open_move[k]) continue;
    const std::size_t ni = ti + static_cast<std::size_t>(space.offset[k]);
    if (closed_[ni] == search_) continue;
    double g_next = g_here + (k >= 4 ? space.diagonal_m : space.m);
    if (with_obstacle_cost) g_next += entry_cost_m(space, distances, ni);
    if (seen_[ni] == search_ && g_[ni] <= g_next) continue;
    seen_[ni] = search_;
    g_[ni] = g_next;
    parent_[ni] = cell;
    const double h_next = space.heuristic(c.x + kMoves[k].dx, c.y + kMoves[k].dy);
    open_.push_back({space.f_key(g_next + h_next), static_cast<float>(h_next), static_cast<int32_t>(ni)});
    std::push_heap(open_.begin(), open_.end(), worse<OpenEntry>);
  }
}

double AstarPlanner::entry_cost_m(const SearchSpace& space, const std::vector<float>& distances, std::size_t cell) {
  const int64_t sq = space.squared_cells[cell];
  if (sq < 0 || static_cast<std::size_t>(sq) >= obstacle_cost_by_sq_.size()) return obstacle_cost_m(distances[cell]);
  double& cost = obstacle_cost_by_sq_[static_cast<std::size_t>(sq)];
  if (std::isnan(cost)) cost = obstacle_cost_m(distances[cell]);
  return cost;
}

// The cell path from the parents, its cost, and the waypoints: the exact start, the centres of
// the cells in between, the exact goal, simplified under the clearance rule when asked.
void AstarPlanner::rebuild_path(const DistanceGrid& grid, const Clearance& rule, Point2 start, Point2 goal,
                                PlanResult& result) const {
  const int w = grid.width();
  const auto goal_index = static_cast<int32_t>(grid.index(grid.world_to_cell(goal)));
  result.cells.clear();
  result.cost_m = g_[static_cast<std::size_t>(goal_index)];
  for (int32_t i = goal_index; i != -1; i = parent_[static_cast<std::size_t>(i)]) {
    result.cells.push_back(CellIndex{i % w, i / w});
  }
  std::reverse(result.cells.begin(), result.cells.end());
  rebuild_waypoints(grid, rule, start, goal, result);
}

void AstarPlanner::rebuild_waypoints(const DistanceGrid& grid, const Clearance& rule, Point2 start, Point2 goal,
                                     PlanResult& result) const {
  std::vector<Point2> chain;
  chain.reserve(result.cells.size() + 1);
  chain.push_back(start);
  for (std::size_t i = 1; i + 1 < result.cells.size(); ++i) chain.push_back(grid.cell_center(result.cells[i]));
  chain.push_back(goal);
  if (!options_.simplify || chain.size() <= 2) {
    result.waypoints = std::move(chain);
  } else if (options_.simplify_keep_clearance_m <= options_.robot_radius_m) {
    result.waypoints = simplify_path(rule, chain);
  } else {
    result.waypoints = simplify_keeping_clearance(grid, rule, result.cells, chain);
  }
}

// simplify_keep_clearance_m: a shortcut from chain point a to b (chain point k lies in cells[k])
// must pass the clearance rule and touch only cells at least min(cap, least of cells a..b) from
// every obstacle, in squared cells as the grid stores them (cap_sq: the least squared distance
// >= the cap). A step to the next point is taken on trust (simplify_indices), so the result is
// never less clear than the chain's own segments (a diagonal step touches the cells beside it).
std::vector<Point2> AstarPlanner::simplify_keeping_clearance(const DistanceGrid& grid, const Clearance& rule,
                                                             const std::vector<CellIndex>& cells,
                                                             const std::vector<Point2>& chain) const {
  const std::vector<int64_t>& squared = grid.all_squared_cells();
  const double cap_cells = options_.simplify_keep_clearance_m / grid.meters_per_cell();
  const auto cap_sq = static_cast<int64_t>(std::ceil(cap_cells * cap_cells * (1.0 - 1e-9)));
  auto visible = [&](std::size_t a, std::size_t b) {
    int64_t need = cap_sq;
    for (std::size_t k = a; k <= b; ++k) need = std::min(need, squared[grid.index(cells[k])]);
    return for_each_segment_cell(grid.geometry(), chain[a], chain[b],
                                 [&](CellIndex c) { return rule.is_passable(c) && squared[grid.index(c)] >= need; });
  };
  std::vector<Point2> out;
  for (const std::size_t i : simplify_indices(chain.size(), visible)) out.push_back(chain[i]);
  return out;
}

PlanResult AstarPlanner::path_through(const DistanceGrid& grid, Point2 start, Point2 goal, std::vector<CellIndex> cells,
                                      double cost_m) const {
  const Clearance rule = Clearance::for_endpoints(grid, options_.robot_radius_m, start, goal);
  auto passable = [&](CellIndex c) { return grid.contains(c) && rule.is_passable(c); };
  bool joined =
      !cells.empty() && cells.front() == grid.world_to_cell(start) && cells.back() == grid.world_to_cell(goal);
  for (std::size_t k = 0; joined && k < cells.size(); ++k) {
    if (!passable(cells[k])) joined = false;
    if (!joined || k == 0) continue;
    const int dx = cells[k].x - cells[k - 1].x;
    const int dy = cells[k].y - cells[k - 1].y;
    joined = std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0) &&
             (dx == 0 || dy == 0 ||
              (passable({cells[k - 1].x + dx, cells[k - 1].y}) && passable({cells[k - 1].x, cells[k - 1].y + dy})));
  }
  if (!joined) throw std::invalid_argument("AstarPlanner::path_through: the cells do not join start and goal");
  PlanResult result;
  result.status = PlanStatus::kPathFound;
  result.cells = std::move(cells);
  result.cost_m = cost_m;
  rebuild_waypoints(grid, rule, start, goal, result);
  return result;
}

PlanResult AstarPlanner::plan(const DistanceGrid& grid, Point2 start, Point2 goal) {
  PlanResult result;
  if (const std::optional<PlanStatus> outside = check_in_map(grid, start, goal)) {
    result.status = *outside;
    return result;
  }
  const Clearance rule = Clearance::for_endpoints(grid, options_.robot_radius_m, start, goal);
  if (const std::optional<PlanStatus> blocked = check_traversable(grid, rule, start, goal)) {
    result.status = *blocked;
    return result;
  }
  result.status = search(grid, rule, grid.world_to_cell(start), grid.world_to_cell(goal), result.expansions);
  if (result.found()) rebuild_path(grid, rule, start, goal, result);
  return result;
}

}  // namespace botlab::planning
