// Path cost field (Dijkstra with the A* rules) and the choice of frontier targets.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ascii_grid.hpp"
#include "botlab/explore/cost_field.hpp"
#include "botlab/explore/frontier_targets.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/clearance.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::explore {
namespace {

using test::box_grid;
using test::fill_rect;

planning::AstarOptions planner_options(double radius_m = 0.1, double obstacle_cost_weight_m = 0.5) {
  planning::AstarOptions o;
  o.robot_radius_m = radius_m;
  o.obstacle_cost_weight_m = obstacle_cost_weight_m;
  o.obstacle_cost_distance_m = 0.3;
  return o;
}

Point2 centre(const OccupancyGrid& g, int x, int y) { return g.cell_center({x, y}); }

TEST(PathCostField, EqualsTheCostOfTheAstarPathToEveryCell) {
  // A room with random pillars: the field's cost of a cell is the cost A* reports for it.
  OccupancyGrid g = box_grid(60, 40, -100, true);
  std::mt19937 rng(5);
  for (int k = 0; k < 10; ++k) {
    const int x = 3 + static_cast<int>(rng() % 54);
    const int y = 3 + static_cast<int>(rng() % 34);
    fill_rect(g, x, y, x + 1, y + static_cast<int>(rng() % 3), 100);
  }
  planning::AstarPlanner planner(planner_options());
  const Point2 start = centre(g, 5, 5);
  fill_rect(g, 4, 4, 6, 6, -100);
  const planning::DistanceGrid clear_grid(g);
  PathCostField field;
  field.compute(clear_grid, planner, start, 0.3);
  ASSERT_EQ(field.status(), CostFieldStatus::kOk);
  int compared = 0;
  for (int y = 1; y < 39; y += 2) {
    for (int x = 1; x < 59; x += 2) {
      const planning::PlanResult r = planner.plan(clear_grid, start, centre(g, x, y));
      if (r.found()) {
        EXPECT_NEAR(field.cost_m({x, y}), r.cost_m, 1e-9) << x << "," << y;
        ++compared;
      } else {
        EXPECT_FALSE(field.reachable({x, y})) << x << "," << y;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(PathCostField, EscapesFromAStartTooCloseToAWall) {
  OccupancyGrid g = box_grid(30, 30, -100, true);
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  PathCostField field;
  field.compute(grid, planner, centre(g, 1, 15), 0.3);  // 1 cell from the wall
  EXPECT_EQ(field.status(), CostFieldStatus::kEscaping);
  EXPECT_TRUE(field.usable());
  EXPECT_GT(field.origin().x, centre(g, 2, 15).x);  // moved into clear space
  EXPECT_TRUE(field.reachable({15, 15}));

  field.compute(grid, planner, {-1.0, 0.5}, 0.3);
  EXPECT_EQ(field.status(), CostFieldStatus::kStartOutsideMap);
  OccupancyGrid solid = box_grid(30, 30, 100, false);
  const planning::DistanceGrid solid_grid(solid);
  field.compute(solid_grid, planner, centre(g, 15, 15), 0.3);
  EXPECT_EQ(field.status(), CostFieldStatus::kStartBlocked);
  EXPECT_FALSE(field.reachable({15, 15}));
}

// A corridor world: the robot at the left end of a long free corridor; a wall separates it from
// a second corridor above. Unknown space lies just beyond the wall above the robot (near by
// straight line, far by path) and at the far right end of the lower corridor (far by straight
// line, near by path... relatively).
//
//   y 20..27: upper room, free, opening to unknown at its left part only via a long detour
//   y 12..13: a wall
//   y 4..11 : lower corridor where the robot is
OccupancyGrid two_frontier_world() {
  OccupancyGrid g(80, 30, 0.05, {0.0, 0.0});  // unknown everywhere
  fill_rect(g, 0, 0, 79, 29, 100);            // solid
  fill_rect(g, 1, 4, 40, 11, -100);           // lower corridor, x 1..40 known free
  fill_rect(g, 41, 4, 41, 11, 0);             // unknown beyond its right end: frontier B
  fill_rect(g, 1, 14, 78, 21, -100);          // upper corridor (beyond the wall y 12..13)
  fill_rect(g, 1, 22, 10, 22, 0);             // unknown strip above its left end: frontier A
  fill_rect(g, 70, 4, 78, 21, -100);          // a connection at the far right...
  fill_rect(g, 41, 4, 69, 11, 0);             // ...through unknown: so A is unreachable for now
  return g;
}

TEST(FrontierTargets, ChoosesByPathCostNotStraightLineDistance) {
  // Frontier A (upper room's top edge, above the robot) is 0.6 m away in a straight line but only
  // reachable the long way round; frontier B is 1.5 m along the corridor. B must win.
  OccupancyGrid g(60, 40, 0.05, {0.0, 0.0});
  fill_rect(g, 0, 0, 59, 39, 100);
  fill_rect(g, 1, 1, 58, 10, -100);    // lower corridor y 1..10, the robot at its left end
  fill_rect(g, 1, 13, 58, 24, -100);   // upper room y 13..24, behind the wall y 11..12
  fill_rect(g, 50, 11, 58, 12, -100);  // the two join at the right end only
  fill_rect(g, 3, 25, 12, 25, 0);      // frontier A: unknown above the upper room's left part
  fill_rect(g, 33, 0, 37, 0, 0);       // frontier B: an unknown gap in the corridor's floor wall
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  const Point2 robot = centre(g, 6, 6);
  PathCostField field;
  field.compute(grid, planner, robot, 0.3);
  ASSERT_TRUE(field.usable());
  FrontierOptions fo;
  fo.min_length_m = 0.1;
  const auto frontiers = find_frontiers(g, fo);
  ASSERT_GE(frontiers.size(), 2u);
  TargetOptions to;
  to.min_clearance_m = 0.15;
  to.size_weight = 0.0;
  const TargetChoice choice = choose_frontier_target(frontiers, grid, field, TargetBlacklist(), to);
  ASSERT_TRUE(choice.best);
  const Frontier& chosen = frontiers[choice.best->frontier];
  // The nearest frontier by straight line is A (its cells at y = 24, 0.9 m above the robot).
  double nearest_straight = 1e9;
  std::size_t nearest_index = 0;
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    const double d = std::hypot(frontiers[i].centroid.x - robot.x, frontiers[i].centroid.y - robot.y);
    if (d < nearest_straight) {
      nearest_straight = d;
      nearest_index = i;
    }
  }
  EXPECT_GT(frontiers[nearest_index].centroid.y, 1.1);  // A (y = 1.2 m) is the straight-line nearest
  EXPECT_NE(choice.best->frontier, nearest_index);
  EXPECT_LT(chosen.centroid.y, 0.2);  // B, in the lower corridor's floor
  // Its target is reachable, safe, near the frontier and not on it.
  EXPECT_TRUE(field.reachable(choice.best->cell));
  EXPECT_GE(grid.distance_m(choice.best->cell), to.min_clearance_m);
  EXPECT_LE(choice.best->frontier_distance_m, to.search_radius_m);
  EXPECT_FALSE(is_frontier_cell(g, choice.best->cell));
  // A's target costs more than B's even though A is nearer in a straight line.
  ASSERT_TRUE(choice.per_frontier[nearest_index]);
  EXPECT_GT(choice.per_frontier[nearest_index]->path_cost_m, choice.best->path_cost_m + 2.0);
}

TEST(FrontierTargets, TargetIsTheReachableSafeCellNearestTheFrontier) {
  // A corridor ending in unknown space: the target lies on the corridor's centre line, as near
  // the frontier as the clearance allows.
  OccupancyGrid g(40, 12, 0.05, {0.0, 0.0});
  fill_rect(g, 0, 0, 39, 11, 100);
  fill_rect(g, 1, 1, 30, 10, -100);
  fill_rect(g, 31, 1, 39, 10, 0);  // unknown beyond x = 30
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  PathCostField field;
  field.compute(grid, planner, centre(g, 4, 5), 0.3);
  const auto frontiers = find_frontiers(g);
  ASSERT_EQ(frontiers.size(), 1u);
  TargetOptions to;
  to.min_clearance_m = 0.2;
  const auto target = frontier_target(frontiers[0], 0, grid, field, TargetBlacklist(), to);
  ASSERT_TRUE(target);
  // Unknown counts as an obstacle: the target keeps 0.2 m (4 cells) from it (x = 31), so x = 27,
  // 3 cells from the frontier.
  EXPECT_EQ(target->cell.x, 27);
  EXPECT_GE(grid.distance_m(target->cell), 0.2f);
  EXPECT_NEAR(target->frontier_distance_m, 0.15, 1e-9);
  // Blacklisting its neighbourhood moves the target away or leaves none.
  TargetBlacklist blacklist(0.3);
  blacklist.add(target->point, "test", 0);
  const auto again = frontier_target(frontiers[0], 0, grid, field, blacklist, to);
  if (again) {
    EXPECT_GT(std::hypot(again->point.x - target->point.x, again->point.y - target->point.y), 0.3);
  }
  // A clearance no cell has: no target.
  to.min_clearance_m = 1.0;
  EXPECT_FALSE(frontier_target(frontiers[0], 0, grid, field, TargetBlacklist(), to));
}

TEST(FrontierTargets, LongerFrontiersWinTiesOfPathCost) {
  // The robot in the middle of a corridor with unknown space at both ends; the right end is a
  // wider opening (a longer frontier) at the same path cost.
  OccupancyGrid g(61, 20, 0.05, {0.0, 0.0});
  fill_rect(g, 0, 0, 60, 19, 100);
  fill_rect(g, 1, 6, 59, 13, -100);   // corridor y 6..13
  fill_rect(g, 1, 6, 1, 13, 0);       // left end unknown: 8 cells of frontier at x = 2
  fill_rect(g, 59, 2, 59, 17, 0);     // right end: unknown column...
  fill_rect(g, 58, 2, 58, 17, -100);  // ...behind a wider free column: 16 cells of frontier
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1, 0.0));
  PathCostField field;
  field.compute(grid, planner, centre(g, 30, 9), 0.3);
  FrontierOptions fo;
  fo.min_length_m = 0.1;
  const auto frontiers = find_frontiers(g, fo);
  ASSERT_EQ(frontiers.size(), 2u);
  TargetOptions to;
  to.min_clearance_m = 0.15;
  to.size_weight = 0.5;
  const TargetChoice choice = choose_frontier_target(frontiers, grid, field, TargetBlacklist(), to);
  ASSERT_TRUE(choice.best);
  EXPECT_GT(frontiers[choice.best->frontier].centroid.x, 1.5);  // the right, longer one
  EXPECT_EQ(choice.reachable, 2u);
}

TEST(FrontierTargets, UnreachableFrontiersHaveNoTarget) {
  const OccupancyGrid g = two_frontier_world();
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  PathCostField field;
  field.compute(grid, planner, centre(g, 5, 7), 0.3);
  const auto frontiers = find_frontiers(g);
  const TargetChoice choice = choose_frontier_target(frontiers, grid, field, TargetBlacklist(), TargetOptions{});
  EXPECT_GE(choice.unreachable, 1u);  // the upper corridor's frontiers: no way there
  ASSERT_TRUE(choice.best);
  EXPECT_LT(frontiers[choice.best->frontier].centroid.y, 0.6);
}

TEST(TargetBlacklist, ContainsPointsWithinItsRadius) {
  TargetBlacklist b(0.3);
  EXPECT_FALSE(b.contains({0, 0}));
  b.add({1.0, 1.0}, "no progress", 5);
  EXPECT_TRUE(b.contains({1.2, 1.2}));
  EXPECT_FALSE(b.contains({1.3, 1.3}));
  EXPECT_EQ(b.entries().at(0).reason, "no progress");
  EXPECT_THROW(TargetBlacklist(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

TEST(FrontierTargets, PruningAndALazyFieldFindTheSameBestOnRandomMaps) {
  // Random rooms-and-clutter maps being explored, random robot positions and blacklists: the
  // pruned choice equals the full one (frontier, cell, score), and skips some frontiers.
  std::size_t skipped = 0;
  std::size_t lazy_settled = 0;
  std::size_t full_settled = 0;
  int compared = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    OccupancyGrid g(80, 60, 0.05, {0.0, 0.0});
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 80; ++x) {
        const bool wall = (x % 20 == 0 && y % 15 > 3) || (y % 30 == 0 && x % 20 > 4);
        const double r = u(rng);
        g.set_log_odds({x, y}, wall || r < 0.01 ? CellOdds{100} : CellOdds{-100});
      }
    }
    for (int k = 0; k < 12; ++k) {  // unknown patches: the frontiers
      const int cx = static_cast<int>(u(rng) * 80), cy = static_cast<int>(u(rng) * 60);
      fill_rect(g, std::max(0, cx - 3), std::max(0, cy - 2), std::min(79, cx + 3), std::min(59, cy + 2), 0);
    }
    const planning::DistanceGrid grid(g);
    planning::AstarPlanner planner(planner_options(0.1));
    PathCostField field;
    field.compute(grid, planner, {0.2 + u(rng) * 3.6, 0.2 + u(rng) * 2.6}, 0.3);
    if (!field.usable()) continue;
    const auto frontiers = find_frontiers(g);
    TargetOptions to;
    to.min_clearance_m = 0.15;
    to.size_weight = seed % 2 ? 0.5 : 0.0;
    TargetBlacklist blacklist(0.3);
    if (seed % 3 == 0) blacklist.add({u(rng) * 4.0, u(rng) * 3.0}, "test", 0);
    const TargetChoice full = choose_frontier_target(frontiers, grid, field, blacklist, to, false);
    const TargetChoice pruned = choose_frontier_target(frontiers, grid, field, blacklist, to, true);
    // The lazy choice on a field settled only as far as it needs: the same best again.
    PathCostField lazy;
    lazy.begin(grid, planner, field.start(), 0.3);
    const TargetChoice on_lazy = choose_frontier_target_lazy(frontiers, grid, lazy, blacklist, to);
    ASSERT_EQ(full.best.has_value(), on_lazy.best.has_value()) << "seed " << seed;
    if (full.best) {
      EXPECT_EQ(full.best->frontier, on_lazy.best->frontier) << "seed " << seed;
      EXPECT_EQ(full.best->cell, on_lazy.best->cell) << "seed " << seed;
      EXPECT_EQ(full.best->score_m, on_lazy.best->score_m) << "seed " << seed;
      EXPECT_LE(lazy.reached_cells(), field.reached_cells());
      lazy_settled += lazy.reached_cells();
      full_settled += field.reached_cells();
    }
    ASSERT_EQ(full.best.has_value(), pruned.best.has_value()) << "seed " << seed;
    if (!full.best) continue;
    ++compared;
    EXPECT_EQ(full.best->frontier, pruned.best->frontier) << "seed " << seed;
    EXPECT_EQ(full.best->cell, pruned.best->cell) << "seed " << seed;
    EXPECT_EQ(full.best->score_m, pruned.best->score_m) << "seed " << seed;
    EXPECT_EQ(pruned.reachable + pruned.unreachable + pruned.skipped, frontiers.size());
    skipped += pruned.skipped;
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(skipped, 0u);
  EXPECT_LE(lazy_settled, full_settled);
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

TEST(PathCostField, SettledToCompletionEqualsCompute) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    OccupancyGrid g(50, 40, 0.05, {0.0, 0.0});
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 50; ++x) g.set_log_odds({x, y}, u(rng) < 0.04 ? CellOdds{100} : CellOdds{-100});
    }
    const planning::DistanceGrid grid(g);
    planning::AstarPlanner planner(planner_options(0.1));
    PathCostField full;
    full.compute(grid, planner, {1.2, 1.0}, 0.3);
    PathCostField lazy;
    lazy.begin(grid, planner, {1.2, 1.0}, 0.3);
    EXPECT_EQ(lazy.reached_cells(), 0u);
    lazy.settle_below(0.5);
    // Every settled cost is final and below the bound; nothing cheaper is left unsettled.
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 50; ++x) {
        if (lazy.settled({x, y})) {
          EXPECT_EQ(lazy.cost_m({x, y}), full.cost_m({x, y}));
          EXPECT_LT(lazy.cost_m({x, y}), 0.5);
        } else {
          EXPECT_GE(full.cost_m({x, y}), 0.5);
          EXPECT_GE(full.cost_m({x, y}), lazy.lower_bound_m());
        }
      }
    }
    lazy.settle_cell({45, 35});
    EXPECT_EQ(lazy.cost_m({45, 35}), full.cost_m({45, 35}));
    lazy.settle_below(std::numeric_limits<double>::infinity());
    EXPECT_TRUE(lazy.complete());
    EXPECT_EQ(lazy.reached_cells(), full.reached_cells());
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 50; ++x) ASSERT_EQ(lazy.cost_m({x, y}), full.cost_m({x, y}));
    }
  }
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

TEST(FrontierTargets, ALazyFieldSettlesOnlyWhatTheChoiceNeeds) {
  // A 20 m corridor, the robot at its west end, a frontier (an unknown gap in the south wall)
  // 1 m east of it and another at the far end: the near one wins without settling the corridor.
  OccupancyGrid g(400, 12, 0.05, {0.0, 0.0});
  fill_rect(g, 0, 0, 399, 11, 100);
  fill_rect(g, 1, 1, 398, 10, -100);
  fill_rect(g, 28, 0, 33, 0, 0);
  fill_rect(g, 390, 0, 395, 0, 0);
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  PathCostField full;
  full.compute(grid, planner, centre(g, 5, 6), 0.3);
  PathCostField lazy;
  lazy.begin(grid, planner, centre(g, 5, 6), 0.3);
  TargetOptions to;
  to.min_clearance_m = 0.15;
  const auto frontiers = find_frontiers(g);
  ASSERT_EQ(frontiers.size(), 2u);
  const TargetChoice a = choose_frontier_target(frontiers, grid, full, TargetBlacklist(), to);
  const TargetChoice b = choose_frontier_target_lazy(frontiers, grid, lazy, TargetBlacklist(), to);
  ASSERT_TRUE(a.best && b.best);
  EXPECT_EQ(a.best->cell, b.best->cell);
  EXPECT_LT(b.best->point.x, 2.0);
  EXPECT_EQ(b.skipped, 1u);
  EXPECT_LT(lazy.reached_cells() * 4, full.reached_cells()) << lazy.reached_cells() << " of " << full.reached_cells();
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

// settled_target on a partly settled field: whenever it says the settled part decides a
// frontier's target, the target is the one the complete field gives (same cell and cost, or none
// for both); at random horizons on random maps, and some frontiers are decided before the field
// is complete.
TEST(FrontierTargets, ASettledTargetEqualsTheCompleteFieldsTarget) {
  int decided_early = 0;
  int undecided = 0;
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed * 31u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    OccupancyGrid g(80, 60, 0.05, {0.0, 0.0});
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 80; ++x) {
        const bool wall = (x % 20 == 0 && y % 15 > 3) || (y % 30 == 0 && x % 20 > 4);
        g.set_log_odds({x, y}, wall || u(rng) < 0.01 ? CellOdds{100} : CellOdds{-100});
      }
    }
    for (int k = 0; k < 12; ++k) {
      const int cx = static_cast<int>(u(rng) * 80), cy = static_cast<int>(u(rng) * 60);
      fill_rect(g, std::max(0, cx - 3), std::max(0, cy - 2), std::min(79, cx + 3), std::min(59, cy + 2), 0);
    }
    const planning::DistanceGrid grid(g);
    planning::AstarPlanner planner(planner_options(0.1));
    const Point2 start{0.2 + u(rng) * 3.6, 0.2 + u(rng) * 2.6};
    PathCostField complete;
    complete.compute(grid, planner, start, 0.3);
    if (!complete.usable()) continue;
    TargetOptions to;
    to.min_clearance_m = 0.15;
    TargetBlacklist blacklist(0.3);
    if (seed % 3 == 0) blacklist.add({u(rng) * 4.0, u(rng) * 3.0}, "test", 0);
    const auto frontiers = find_frontiers(g);
    PathCostField partial;
    partial.begin(grid, planner, start, 0.3);
    partial.settle_below(0.5 + u(rng) * 3.0);
    for (std::size_t i = 0; i < frontiers.size(); ++i) {
      const std::vector<TargetCandidate> candidates = target_candidates(frontiers[i], grid, to);
      bool decided = false;
      double least_m = 0.0;
      const auto t = settled_target(candidates, frontiers[i], i, grid, partial, blacklist, to, decided, least_m);
      const auto expected = select_target(candidates, frontiers[i], i, grid, complete, blacklist, to);
      if (!decided) {
        ++undecided;
        EXPECT_FALSE(t.has_value());
        if (expected) {
          EXPECT_LE(least_m, expected->path_cost_m) << "seed " << seed << " frontier " << i;
        }
        continue;
      }
      if (!partial.complete()) ++decided_early;
      ASSERT_EQ(t.has_value(), expected.has_value()) << "seed " << seed << " frontier " << i;
      if (!t) continue;
      EXPECT_EQ(t->cell, expected->cell) << "seed " << seed << " frontier " << i;
      EXPECT_EQ(t->path_cost_m, expected->path_cost_m) << "seed " << seed << " frontier " << i;
    }
  }
  EXPECT_GT(decided_early, 10);
  EXPECT_GT(undecided, 10);
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

// Every verdict of PathCostField::reachability against the complete field, on a field settled
// only to `bound_m` (so most cells are not settled).
void expect_verdicts_match(const planning::DistanceGrid& grid, const planning::AstarPlanner& planner, Point2 start,
                           double bound_m, std::size_t max_cells, bool expect_all_known) {
  PathCostField full;
  full.compute(grid, planner, start, 0.3);
  PathCostField lazy;
  lazy.begin(grid, planner, start, 0.3);
  lazy.settle_below(bound_m);
  int reachable = 0, unreachable = 0, unknown = 0;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const Reachability r = lazy.reachability({x, y}, max_cells);
      if (r == Reachability::kUnknown) {
        ++unknown;
        continue;
      }
      ASSERT_EQ(r == Reachability::kReachable, full.reachable({x, y})) << x << "," << y << " bound " << bound_m;
      ++(r == Reachability::kReachable ? reachable : unreachable);
    }
  }
  if (expect_all_known) {
    EXPECT_EQ(unknown, 0);
  }
  if (full.usable()) {
    EXPECT_GT(reachable, 0);
  }
  EXPECT_GT(unreachable, 0);
  // The floods leave the search alone: settled to the end it is the complete field.
  lazy.settle_below(std::numeric_limits<double>::infinity());
  EXPECT_EQ(lazy.reached_cells(), full.reached_cells());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) ASSERT_EQ(lazy.cost_m({x, y}), full.cost_m({x, y}));
  }
}

TEST(PathCostField, ReachabilityEqualsTheCompleteFieldOnRandomGrids) {
  // Dense random walls at a 0.1 m radius cut the free space into many components; starts in the
  // open and on a blocked cell (escape seeds), bounds from none settled to a few metres.
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    OccupancyGrid g(60, 45, 0.05, {0.0, 0.0});
    for (int y = 0; y < 45; ++y) {
      for (int x = 0; x < 60; ++x) g.set_log_odds({x, y}, u(rng) < 0.035 ? CellOdds{100} : CellOdds{-100});
    }
    fill_rect(g, 28, 20, 32, 24, -100);  // a clear start
    g.set_log_odds({10, 10}, 100);       // a start on a wall: escape
    const planning::DistanceGrid grid(g);
    planning::AstarPlanner planner(planner_options(0.1));
    for (const Point2 start : {centre(g, 30, 22), centre(g, 10, 10)}) {
      for (const double bound_m : {0.0, 0.4, 1.5}) {
        expect_verdicts_match(grid, planner, start, bound_m, std::numeric_limits<std::size_t>::max(), true);
        expect_verdicts_match(grid, planner, start, bound_m, 15, false);  // small floods: unknown, or right
      }
    }
  }
}

TEST(PathCostField, ReachabilityProvesARoomBehindANarrowGapUnreachableWithoutSettling) {
  // Two rooms; the wall between them has a gap of 3 cells (0.15 m), narrower than the 0.2 m a
  // 0.1 m radius needs, so the right room is unreachable: the flood fills it, not the left one.
  OccupancyGrid g = box_grid(61, 30, -100, true);
  fill_rect(g, 30, 0, 30, 29, 100);
  fill_rect(g, 30, 14, 30, 16, -100);
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.1));
  PathCostField field;
  field.begin(grid, planner, centre(g, 10, 15), 0.3);
  ASSERT_EQ(field.status(), CostFieldStatus::kOk);
  EXPECT_EQ(field.reachability({45, 15}, 100000), Reachability::kUnreachable);
  EXPECT_EQ(field.reached_cells(), 0u);
  EXPECT_LT(field.flooded_cells(), 30u * 30u);  // at most the right room
  const std::size_t flooded = field.flooded_cells();
  EXPECT_EQ(field.reachability({50, 5}, 100000), Reachability::kUnreachable);  // the same component: no flood
  EXPECT_EQ(field.flooded_cells(), flooded);
  EXPECT_EQ(field.reachability({20, 20}, 100000), Reachability::kReachable);
  EXPECT_EQ(field.reachability({45, 15}, 10), Reachability::kUnreachable);  // kept until the next begin()
  field.begin(grid, planner, centre(g, 10, 15), 0.3);
  EXPECT_EQ(field.reachability({45, 15}, 10), Reachability::kUnknown);  // a new search floods again
  field.compute(grid, planner, centre(g, 10, 15), 0.3);
  EXPECT_FALSE(field.reachable({45, 15}));
  EXPECT_TRUE(field.reachable({20, 20}));
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

TEST(PathCostField, PathToASettledCellIsALeastCostPathAsAstarPlansIt) {
  // On random rooms with the explorer's obstacle cost: the field's path to every settled cell is
  // an 8-connected path without corner cutting whose cost (summed as the planner does) is the
  // field's cost and A*'s, and path_through makes clear waypoints of it from start to goal.
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    OccupancyGrid g = box_grid(50, 40, -100, true);
    for (int y = 1; y < 39; ++y) {
      for (int x = 1; x < 49; ++x) {
        if (u(rng) < 0.02) g.set_log_odds({x, y}, 100);
      }
    }
    fill_rect(g, 6, 6, 10, 10, -100);
    const planning::DistanceGrid grid(g);
    planning::AstarPlanner planner(planner_options(0.1, 0.5));
    const Point2 start = centre(g, 8, 8);
    PathCostField field;
    field.begin(grid, planner, start, 0.3);
    field.settle_below(1.2);  // a partly settled field, as the explorer leaves it
    const planning::Clearance clear(grid, 0.1);
    int compared = 0;
    for (int y = 1; y < 39; y += 3) {
      for (int x = 1; x < 49; x += 3) {
        if (!field.settled({x, y})) {
          EXPECT_TRUE(field.path_to({x, y}).empty());
          continue;
        }
        const std::vector<CellIndex> cells = field.path_to({x, y});
        ASSERT_FALSE(cells.empty());
        EXPECT_EQ(cells.front(), grid.world_to_cell(start));
        EXPECT_EQ(cells.back(), (CellIndex{x, y}));
        double cost = 0.0;
        for (std::size_t k = 1; k < cells.size(); ++k) {
          const int dx = cells[k].x - cells[k - 1].x;
          const int dy = cells[k].y - cells[k - 1].y;
          ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0));
          ASSERT_TRUE(clear.is_passable(cells[k]));
          if (dx != 0 && dy != 0) {
            ASSERT_TRUE(clear.is_passable({cells[k - 1].x + dx, cells[k - 1].y}));
            ASSERT_TRUE(clear.is_passable({cells[k - 1].x, cells[k - 1].y + dy}));
          }
          cost += (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * grid.meters_per_cell() +
                  planner.obstacle_cost_m(static_cast<double>(grid.distance_m(cells[k])));
        }
        EXPECT_NEAR(cost, field.cost_m({x, y}), 1e-9);
        const Point2 goal = centre(g, x, y);
        const planning::PlanResult astar = planner.plan(grid, start, goal);
        ASSERT_TRUE(astar.found());
        EXPECT_NEAR(astar.cost_m, field.cost_m({x, y}), 1e-9);
        const planning::PlanResult through = planner.path_through(grid, start, goal, cells, field.cost_m({x, y}));
        ASSERT_TRUE(through.found());
        EXPECT_EQ(through.waypoints.front().x, start.x);
        EXPECT_EQ(through.waypoints.back().x, goal.x);
        EXPECT_EQ(through.waypoints.back().y, goal.y);
        EXPECT_TRUE(planning::Clearance::for_endpoints(grid, 0.1, start, goal).path_is_clear(through.waypoints));
        ++compared;
      }
    }
    EXPECT_GT(compared, 10);
  }
}

TEST(AstarPathThrough, RejectsCellsThatDoNotJoinStartAndGoal) {
  OccupancyGrid g = box_grid(20, 20, -100, true);
  fill_rect(g, 10, 1, 10, 18, 100);
  const planning::DistanceGrid grid(g);
  planning::AstarPlanner planner(planner_options(0.05, 0.0));
  const Point2 start = centre(g, 4, 4);
  const Point2 goal = centre(g, 6, 6);
  EXPECT_NO_THROW(planner.path_through(grid, start, goal, {{4, 4}, {5, 5}, {6, 6}}, 0.0));
  EXPECT_THROW(planner.path_through(grid, start, goal, {{4, 4}, {6, 6}}, 0.0), std::invalid_argument);  // a jump
  EXPECT_THROW(planner.path_through(grid, start, goal, {{5, 5}, {6, 6}}, 0.0),
               std::invalid_argument);  // not from start
  EXPECT_THROW(planner.path_through(grid, start, goal, {}, 0.0), std::invalid_argument);
  // Through the wall.
  EXPECT_THROW(planner.path_through(grid, centre(g, 9, 5), centre(g, 11, 5), {{9, 5}, {10, 5}, {11, 5}}, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace botlab::explore
