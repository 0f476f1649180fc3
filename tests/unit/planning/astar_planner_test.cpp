// A*: optimal against a Dijkstra brute force, no corner cutting, every segment clear, failure
// kinds as values, radius respected, search limit, determinism, option checks.
#include "botlab/planning/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>

#include "botlab/planning/clearance.hpp"
#include "botlab/planning/grid_segment.hpp"
#include "random_grids.hpp"

namespace botlab::planning {
namespace {

using test::free_grid;
using test::random_grid;

constexpr double kSqrt2 = 1.4142135623730951;

double entry_cost(const AstarOptions& o, double d) {
  if (o.obstacle_cost_weight_m == 0.0 || d >= o.obstacle_cost_distance_m) return 0.0;
  const double D = o.obstacle_cost_distance_m;
  return o.obstacle_cost_weight_m * std::pow((D - d) / D, o.obstacle_cost_exponent);
}

bool move_allowed(const Clearance& rule, CellIndex from, CellIndex to) {
  if (!rule.is_passable(to)) return false;
  if (from.x != to.x && from.y != to.y) {
    return rule.is_passable({to.x, from.y}) && rule.is_passable({from.x, to.y});
  }
  return true;
}

// Least cost from s to t over passable cells (plain Dijkstra, no heuristic); infinity if none.
double dijkstra_cost(const DistanceGrid& grid, const Clearance& rule, const AstarOptions& o, CellIndex s, CellIndex t) {
  const int w = grid.width(), h = grid.height();
  std::vector<double> best(static_cast<std::size_t>(w) * h, INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  best[grid.index(s)] = 0.0;
  open.push({0.0, static_cast<int>(grid.index(s))});
  while (!open.empty()) {
    const auto [cost, i] = open.top();
    open.pop();
    if (cost > best[static_cast<std::size_t>(i)]) continue;
    const CellIndex c{i % w, i / w};
    if (c == t) return cost;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const CellIndex n{c.x + dx, c.y + dy};
        if (!move_allowed(rule, c, n)) continue;
        const double step =
            (dx != 0 && dy != 0 ? kSqrt2 : 1.0) * grid.meters_per_cell() + entry_cost(o, grid.distance_m(n));
        const std::size_t ni = grid.index(n);
        if (cost + step < best[ni]) {
          best[ni] = cost + step;
          open.push({best[ni], static_cast<int>(ni)});
        }
      }
    }
  }
  return INFINITY;
}

// The cell path is connected by allowed moves, starts and ends right, and costs what it says.
void expect_valid_cell_path(const DistanceGrid& grid, const Clearance& rule, const AstarOptions& o, const PlanResult& r,
                            CellIndex s, CellIndex t) {
  ASSERT_FALSE(r.cells.empty());
  EXPECT_EQ(r.cells.front(), s);
  EXPECT_EQ(r.cells.back(), t);
  double cost = 0.0;
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    const CellIndex a = r.cells[i - 1], b = r.cells[i];
    ASSERT_LE(std::abs(a.x - b.x), 1);
    ASSERT_LE(std::abs(a.y - b.y), 1);
    ASSERT_FALSE(a == b);
    ASSERT_TRUE(move_allowed(rule, a, b)) << "move " << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    cost += (a.x != b.x && a.y != b.y ? kSqrt2 : 1.0) * grid.meters_per_cell() + entry_cost(o, grid.distance_m(b));
  }
  EXPECT_NEAR(cost, r.cost_m, 1e-9 * (1.0 + cost));
}

Point2 random_point_in(const DistanceGrid& grid, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(0.0, grid.width()), uy(0.0, grid.height());
  return {grid.origin().x + ux(rng) * grid.meters_per_cell(), grid.origin().y + uy(rng) * grid.meters_per_cell()};
}

// Random maps from sparse to dense for the radius (denser ones split the map, so both outcomes
// occur), random start and goal points; every result is checked against the brute force.
void check_random_queries(const AstarOptions& options, uint32_t seed) {
  std::mt19937 rng(seed);
  AstarPlanner planner(options);
  const double radius_cells = options.robot_radius_m / 0.05;
  const double densest = 0.35 / (1.0 + radius_cells * radius_cells);
  int found = 0, compared = 0;
  for (int map_i = 0; map_i < 12; ++map_i) {
    const double density = densest * (map_i + 1) / 12.0;
    const OccupancyGrid map = random_grid(28 + map_i, 24, density, 0.1 * density, seed + map_i);
    const DistanceGrid grid(map);
    for (int q = 0; q < 25; ++q) {
      const Point2 start = random_point_in(grid, rng), goal = random_point_in(grid, rng);
      const PlanResult r = planner.plan(grid, start, goal);
      const Clearance rule = Clearance::for_endpoints(grid, options.robot_radius_m, start, goal);
      const CellIndex s = grid.world_to_cell(start), t = grid.world_to_cell(goal);
      SCOPED_TRACE(::testing::Message() << "map " << map_i << " query " << q);
      if (!rule.is_passable(s)) {
        EXPECT_EQ(r.status, PlanStatus::kStartNotTraversable);
        continue;
      }
      if (!rule.is_passable(t)) {
        EXPECT_EQ(r.status, PlanStatus::kGoalNotTraversable);
        continue;
      }
      const double best = dijkstra_cost(grid, rule, options, s, t);
      ++compared;
      if (std::isinf(best)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath);
        continue;
      }
      ASSERT_EQ(r.status, PlanStatus::kPathFound);
      ++found;
      EXPECT_NEAR(r.cost_m, best, 1e-9 * (1.0 + best));
      expect_valid_cell_path(grid, rule, options, r, s, t);
      ASSERT_GE(r.waypoints.size(), 2u);
      EXPECT_EQ(r.waypoints.front().x, start.x);
      EXPECT_EQ(r.waypoints.front().y, start.y);
      EXPECT_EQ(r.waypoints.back().x, goal.x);
      EXPECT_EQ(r.waypoints.back().y, goal.y);
      EXPECT_TRUE(rule.path_is_clear(r.waypoints));
    }
  }
  // The property was exercised on real paths and on real search failures.
  EXPECT_GT(found, 50);
  EXPECT_GT(compared - found, 5);
}

TEST(Astar, OptimalAgainstDijkstraOnRandomGrids) {
  for (double radius : {0.0, 0.05, 0.1}) {
    SCOPED_TRACE(::testing::Message() << "radius " << radius);
    AstarOptions o;
    o.robot_radius_m = radius;
    check_random_queries(o, 11);
  }
}

TEST(Astar, OptimalWithObstacleCost) {
  AstarOptions o;
  o.robot_radius_m = 0.05;
  o.obstacle_cost_weight_m = 0.2;
  o.obstacle_cost_distance_m = 0.25;
  o.obstacle_cost_exponent = 2.0;
  check_random_queries(o, 21);
}

TEST(Astar, UnsimplifiedPathIsOnePointPerCell) {
  AstarOptions o;
  o.simplify = false;
  AstarPlanner planner(o);
  const DistanceGrid grid(free_grid(20, 20));
  const PlanResult r = planner.plan(grid, {0.07, 0.07}, {0.93, 0.52});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.waypoints.size(), r.cells.size());
  EXPECT_TRUE(Clearance(grid, o.robot_radius_m).path_is_clear(r.waypoints));
}

TEST(Astar, StraightLineInFreeSpaceIsTwoWaypoints) {
  AstarPlanner planner;
  const DistanceGrid grid(free_grid(100, 60));
  const PlanResult r = planner.plan(grid, {0.5, 0.5}, {4.5, 2.5});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.waypoints.size(), 2u);
}

TEST(Astar, NoCornerCutting) {
  // Two obstacles touching diagonally; radius 0: the diagonal between them is not allowed.
  //   y=1:  .  #
  //   y=0:  #  .
  OccupancyGrid map = free_grid(2, 2);
  map.set_log_odds({0, 0}, 100);
  map.set_log_odds({1, 1}, 100);
  AstarOptions o;
  o.robot_radius_m = 0.0;
  AstarPlanner planner(o);
  const DistanceGrid grid(map);
  EXPECT_EQ(planner.plan(grid, {0.075, 0.025}, {0.025, 0.075}).status, PlanStatus::kNoPath);
  // With one side free the path goes round through it: 3 cells, not the diagonal.
  map.set_log_odds({1, 1}, -100);
  const PlanResult r = planner.plan(DistanceGrid(map), {0.075, 0.025}, {0.025, 0.075});
  ASSERT_TRUE(r.found());
  ASSERT_EQ(r.cells.size(), 3u);
  EXPECT_EQ(r.cells[1], (CellIndex{1, 1}));
}

TEST(Astar, EachFailureIsAValue) {
  OccupancyGrid map = free_grid(40, 40);                        // 2 m x 2 m
  for (int y = 0; y < 40; ++y) map.set_log_odds({20, y}, 100);  // a wall splits the map
  const DistanceGrid grid(map);
  AstarPlanner planner;
  EXPECT_EQ(planner.plan(grid, {-0.1, 0.5}, {0.5, 0.5}).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(planner.plan(grid, {0.5, 0.5}, {0.5, 2.01}).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(planner.plan(grid, {NAN, 0.5}, {0.5, 0.5}).status, PlanStatus::kStartOutsideMap);
  EXPECT_EQ(planner.plan(grid, {0.5, 0.5}, {1e300, 0.5}).status, PlanStatus::kGoalOutsideMap);
  EXPECT_EQ(planner.plan(grid, {1.0, 0.5}, {0.5, 0.5}).status, PlanStatus::kStartNotTraversable);
  EXPECT_EQ(planner.plan(grid, {0.5, 0.5}, {0.97, 0.5}).status, PlanStatus::kGoalNotTraversable);
  EXPECT_EQ(planner.plan(grid, {0.5, 0.5}, {1.5, 0.5}).status, PlanStatus::kNoPath);
  AstarOptions limited;
  limited.max_expansions = 10;
  AstarPlanner small(limited);
  const PlanResult r = small.plan(grid, {0.1, 0.1}, {0.9, 1.9});
  EXPECT_EQ(r.status, PlanStatus::kSearchLimitReached);
  EXPECT_EQ(r.expansions, 10u);
  EXPECT_TRUE(r.waypoints.empty());
  EXPECT_STREQ(to_string(PlanStatus::kSearchLimitReached), "search_limit_reached");
  EXPECT_STREQ(to_string(PlanStatus::kPathFound), "path_found");
}

TEST(Astar, SearchLimitIsABoundNotAChange) {
  const DistanceGrid grid(random_grid(50, 50, 0.15, 0.0, 5));
  AstarOptions o;
  o.robot_radius_m = 0.0;
  AstarPlanner unlimited(o);
  std::mt19937 rng(3);
  for (int q = 0; q < 40; ++q) {
    const Point2 s = random_point_in(grid, rng), t = random_point_in(grid, rng);
    const PlanResult full = unlimited.plan(grid, s, t);
    if (full.status != PlanStatus::kPathFound && full.status != PlanStatus::kNoPath) continue;
    AstarOptions exact = o;
    exact.max_expansions = full.expansions;  // just enough
    EXPECT_EQ(AstarPlanner(exact).plan(grid, s, t).status, full.status);
    if (full.expansions == 0) continue;
    AstarOptions short_of = o;
    short_of.max_expansions = full.expansions - 1;
    const PlanResult cut = AstarPlanner(short_of).plan(grid, s, t);
    EXPECT_EQ(cut.status, PlanStatus::kSearchLimitReached);
    EXPECT_EQ(cut.expansions, full.expansions - 1);
  }
}

TEST(Astar, RadiusRespectedInAGap) {
  // A wall across a 60 x 41 map at y = 20 with a gap of `gap` free cells.
  auto map_with_gap = [](int gap) {
    OccupancyGrid map = free_grid(60, 41);
    for (int x = 0; x < 60; ++x) {
      if (x < 30 || x >= 30 + gap) map.set_log_odds({x, 20}, 100);
    }
    return map;
  };
  AstarPlanner planner;  // radius 0.1 m = 2 cells
  const Point2 below{1.5, 0.5}, above{1.5, 1.5};
  // 3 free cells: the middle one is exactly 2 cells from both sides, which is not clear.
  EXPECT_EQ(planner.plan(DistanceGrid(map_with_gap(3)), below, above).status, PlanStatus::kNoPath);
  // 5 free cells: the middle one is 3 cells from both sides.
  const DistanceGrid wide(map_with_gap(5));
  const PlanResult r = planner.plan(wide, below, above);
  ASSERT_TRUE(r.found());
  for (const CellIndex c : r.cells) EXPECT_GT(wide.squared_cells(c), 4);
  EXPECT_TRUE(Clearance(wide, 0.1).path_is_clear(r.waypoints));
}

TEST(Astar, StartPointClearInABlockedCellIsExempt) {
  // Wall column x = 10. Cell 8 is exactly 2 cells (0.1 m) from it: not clear. A start at cell
  // 8's left edge is 2.5 cells from the wall's centre: the robot itself is clear.
  OccupancyGrid map = free_grid(12, 12);
  for (int y = 0; y < 12; ++y) map.set_log_odds({10, y}, 100);
  const DistanceGrid grid(map);
  AstarPlanner planner;
  const PlanResult ok = planner.plan(grid, {0.40, 0.325}, {0.10, 0.325});
  ASSERT_EQ(ok.status, PlanStatus::kPathFound);
  EXPECT_TRUE(Clearance::for_endpoints(grid, 0.1, {0.40, 0.325}, {0.10, 0.325}).path_is_clear(ok.waypoints));
  // At cell 8's right edge the robot is 1.5 cells from the wall: refused.
  EXPECT_EQ(planner.plan(grid, {0.4499, 0.325}, {0.10, 0.325}).status, PlanStatus::kStartNotTraversable);
  // The same for goals.
  EXPECT_EQ(planner.plan(grid, {0.10, 0.325}, {0.40, 0.325}).status, PlanStatus::kPathFound);
  EXPECT_EQ(planner.plan(grid, {0.10, 0.325}, {0.4499, 0.325}).status, PlanStatus::kGoalNotTraversable);
}

TEST(Astar, StartAndGoalInOneCell) {
  AstarPlanner planner;
  const DistanceGrid grid(free_grid(10, 10));
  const PlanResult r = planner.plan(grid, {0.21, 0.22}, {0.24, 0.23});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.waypoints.size(), 2u);
  EXPECT_EQ(r.cost_m, 0.0);
}

TEST(Astar, DeterministicAndIndependentOfHistory) {
  const DistanceGrid a(random_grid(40, 30, 0.1, 0.0, 1));
  const DistanceGrid b(random_grid(25, 45, 0.1, 0.0, 2));
  AstarOptions o;
  o.robot_radius_m = 0.05;
  AstarPlanner reused(o);
  std::mt19937 rng(4);
  for (int q = 0; q < 30; ++q) {
    const DistanceGrid& g = q % 2 ? a : b;
    const Point2 s = random_point_in(g, rng), t = random_point_in(g, rng);
    const PlanResult first = reused.plan(g, s, t);
    const PlanResult fresh = AstarPlanner(o).plan(g, s, t);
    ASSERT_EQ(first.status, fresh.status);
    ASSERT_EQ(first.cells.size(), fresh.cells.size());
    for (std::size_t i = 0; i < first.cells.size(); ++i) ASSERT_EQ(first.cells[i], fresh.cells[i]);
    ASSERT_EQ(first.waypoints.size(), fresh.waypoints.size());
    EXPECT_EQ(first.expansions, fresh.expansions);
  }
}

TEST(Astar, ObstacleCostKeepsPathsFartherFromWalls) {
  // A 1.5 m wide corridor; start and goal near its lower wall.
  OccupancyGrid map = free_grid(80, 32);
  for (int x = 0; x < 80; ++x) {
    map.set_log_odds({x, 0}, 100);
    map.set_log_odds({x, 31}, 100);
  }
  const DistanceGrid grid(map);
  auto mean_clearance = [&](const PlanResult& r) {
    double sum = 0.0;
    for (const CellIndex c : r.cells) sum += grid.distance_m(c);
    return sum / static_cast<double>(r.cells.size());
  };
  AstarOptions plain;
  plain.simplify = false;
  AstarOptions careful = plain;
  careful.obstacle_cost_weight_m = 1.0;
  careful.obstacle_cost_distance_m = 0.5;
  const Point2 s{0.3, 0.2}, t{3.7, 0.2};
  const PlanResult p = AstarPlanner(plain).plan(grid, s, t);
  const PlanResult c = AstarPlanner(careful).plan(grid, s, t);
  ASSERT_TRUE(p.found());
  ASSERT_TRUE(c.found());
  EXPECT_GT(mean_clearance(c), mean_clearance(p) + 0.2);
  EXPECT_DOUBLE_EQ(AstarPlanner(careful).obstacle_cost_m(0.5), 0.0);
  EXPECT_DOUBLE_EQ(AstarPlanner(careful).obstacle_cost_m(0.25), 0.25);
  EXPECT_DOUBLE_EQ(AstarPlanner(plain).obstacle_cost_m(0.0), 0.0);
}

TEST(Astar, OptionsCheckedOnce) {
  auto bad = [](auto edit) {
    AstarOptions o;
    edit(o);
    EXPECT_THROW(AstarPlanner{o}, std::invalid_argument);
  };
  bad([](AstarOptions& o) { o.robot_radius_m = -0.1; });
  bad([](AstarOptions& o) { o.robot_radius_m = INFINITY; });
  bad([](AstarOptions& o) { o.obstacle_cost_weight_m = -1.0; });
  bad([](AstarOptions& o) { o.obstacle_cost_exponent = NAN; });
  bad([](AstarOptions& o) {
    o.obstacle_cost_weight_m = 1.0;
    o.obstacle_cost_distance_m = 0.0;
  });
  EXPECT_NO_THROW(AstarPlanner{AstarOptions{}});
}

// simplify_keep_clearance_m: the least obstacle distance [m] of the cells a waypoint path touches
// (supercover of each segment, as Clearance).
double least_touched_distance_m(const DistanceGrid& grid, const std::vector<Point2>& path) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    for_each_segment_cell(grid.geometry(), path[i - 1], path[i], [&](CellIndex c) {
      least = std::min(least, static_cast<double>(grid.distance_m(c)));
      return true;
    });
  }
  return least;
}

// The unsimplified waypoint chain of a plan: start, the centres of the cells between, goal.
std::vector<Point2> cell_chain(const DistanceGrid& grid, const PlanResult& r) {
  std::vector<Point2> chain{r.waypoints.front()};
  for (std::size_t i = 1; i + 1 < r.cells.size(); ++i) chain.push_back(grid.cell_center(r.cells[i]));
  chain.push_back(r.waypoints.back());
  return chain;
}

AstarOptions explorer_like(double keep_m) {
  AstarOptions o;
  o.robot_radius_m = 0.17;
  o.obstacle_cost_weight_m = 0.5;
  o.obstacle_cost_distance_m = 0.3;
  o.simplify_keep_clearance_m = keep_m;
  return o;
}

TEST(AstarKeepClearance, RoundsACornerAsWideAsTheCellPath) {
  // 4 m x 4 m, the top-left quadrant a wall block: the path from bottom left to top right
  // rounds its corner at (2, 2). Plain string pulling pulls the middle waypoint to the robot
  // radius; keeping the clearance keeps the cell path's (the obstacle cost holds it >= ~0.3 m).
  OccupancyGrid map = free_grid(80, 80);
  for (int y = 40; y < 80; ++y) {
    for (int x = 0; x < 40; ++x) map.set_log_odds({x, y}, 100);
  }
  const DistanceGrid grid(map);
  const Point2 s = grid.cell_center({10, 20}), t = grid.cell_center({70, 70});
  AstarPlanner plain(explorer_like(0.0));
  AstarPlanner keeping(explorer_like(0.3));
  const PlanResult a = plain.plan(grid, s, t);
  const PlanResult b = keeping.plan(grid, s, t);
  ASSERT_TRUE(a.found());
  ASSERT_TRUE(b.found());
  EXPECT_EQ(a.cells, b.cells);  // the same search; only the shortcuts differ
  const double cell_path_m = least_touched_distance_m(grid, cell_chain(grid, b));
  EXPECT_GE(cell_path_m, 0.25);
  EXPECT_LT(least_touched_distance_m(grid, a.waypoints), 0.2);
  EXPECT_GE(least_touched_distance_m(grid, b.waypoints), std::min(0.3, cell_path_m) - 1e-6);
  EXPECT_TRUE(Clearance(grid, 0.17).path_is_clear(b.waypoints));
  EXPECT_LE(b.waypoints.size(), 12u);  // still a few waypoints, not one per cell
}

TEST(AstarKeepClearance, NeverLessClearThanTheCellPathOnRandomGrids) {
  AstarPlanner keeping(explorer_like(0.3));
  int checked = 0;
  for (uint32_t seed = 0; seed < 30; ++seed) {
    const DistanceGrid grid(random_grid(90, 90, 0.01, 0.0, seed));
    const Point2 s = grid.cell_center({5, 5}), t = grid.cell_center({84, 84});
    const PlanResult r = keeping.plan(grid, s, t);
    if (!r.found()) continue;
    ++checked;
    const Clearance rule = Clearance::for_endpoints(grid, 0.17, s, t);
    EXPECT_TRUE(rule.path_is_clear(r.waypoints)) << "seed " << seed;
    const double chain_m = least_touched_distance_m(grid, cell_chain(grid, r));
    EXPECT_GE(least_touched_distance_m(grid, r.waypoints), std::min(0.3, chain_m) - 1e-6) << "seed " << seed;
    EXPECT_EQ(r.waypoints.front().x, s.x);
    EXPECT_EQ(r.waypoints.back().y, t.y);
  }
  EXPECT_GT(checked, 10);
}

TEST(AstarKeepClearance, RejectsABadValue) {
  AstarOptions o;
  o.simplify_keep_clearance_m = -0.1;
  EXPECT_THROW(AstarPlanner{o}, std::invalid_argument);
  o.simplify_keep_clearance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AstarPlanner{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::planning
