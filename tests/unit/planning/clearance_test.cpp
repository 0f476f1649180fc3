// Clearance rules: point clearance against brute force, endpoint exemption, BotLab's waypoint
// rule and its tie.
#include "botlab/planning/clearance.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "random_grids.hpp"

namespace botlab::planning {
namespace {

bool point_clear_brute_force(const OccupancyGrid& map, Point2 p, double radius_m) {
  const CellIndex c = map.frame().world_to_cell(p);
  if (!map.contains(c)) return false;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (map.log_odds({x, y}) < 0) continue;  // BotLab: occupied and unknown are obstacles
      const Point2 o = map.cell_center({x, y});
      if (std::hypot(o.x - p.x, o.y - p.y) <= radius_m * (1 + 1e-9)) return false;
    }
  }
  return true;
}

TEST(Clearance, PointClearMatchesBruteForce) {
  std::mt19937 rng(8);
  for (int m = 0; m < 6; ++m) {
    const OccupancyGrid map = test::random_grid(20, 15, 0.05 * m, 0.02, 30 + m);
    const DistanceGrid grid(map);
    std::uniform_real_distribution<double> ux(-0.1, 1.1), uy(-0.1, 0.85);
    for (int i = 0; i < 300; ++i) {
      const Point2 p{map.origin().x + ux(rng), map.origin().y + uy(rng)};
      for (double r : {0.0, 0.04, 0.1, 0.17}) {
        ASSERT_EQ(point_is_clear(grid, p, r), point_clear_brute_force(map, p, r))
            << "map " << m << " p " << p.x << "," << p.y << " r " << r;
      }
    }
  }
}

TEST(Clearance, EndpointExemption) {
  OccupancyGrid map = test::free_grid(12, 12);
  for (int y = 0; y < 12; ++y) map.set_log_odds({10, y}, 100);
  const DistanceGrid grid(map);
  // Cell 8 is 2 cells from the wall (blocked for 0.1 m); its left edge is 2.55 cells away.
  const Clearance rule = Clearance::for_endpoints(grid, 0.1, {0.40, 0.325}, {0.10, 0.325});
  EXPECT_EQ(rule.num_exempt(), 1);
  EXPECT_TRUE(rule.is_passable({8, 6}));
  EXPECT_FALSE(rule.is_passable({8, 5}));
  EXPECT_FALSE(Clearance(grid, 0.1).is_passable({8, 6}));
  EXPECT_FALSE(rule.is_passable({-1, 6}));
  // Its right edge is 1.5 cells away: no exemption.
  EXPECT_EQ(Clearance::for_endpoints(grid, 0.1, {0.4499, 0.325}, {0.10, 0.325}).num_exempt(), 0);
  // Segments through a blocked cell are not clear, through the exempt one they are.
  EXPECT_TRUE(rule.segment_is_clear({0.40, 0.325}, {0.20, 0.325}));
  EXPECT_FALSE(rule.segment_is_clear({0.42, 0.27}, {0.20, 0.27}));
  EXPECT_FALSE(rule.path_is_clear({}));
  Clearance many(grid, 0.1);
  many.exempt({1, 1});
  many.exempt({2, 2});
  many.exempt({1, 1});  // already exempt
  EXPECT_THROW(many.exempt({3, 3}), std::logic_error);
}

TEST(Clearance, BotlabWaypointRuleAllowsTheTie) {
  OccupancyGrid map = test::free_grid(10, 10);
  map.set_log_odds({5, 5}, 100);
  map.set_log_odds({0, 9}, 0);  // unknown does not count for this rule
  const auto at = [&](int x, int y) { return map.cell_center({x, y}); };
  EXPECT_TRUE(waypoint_is_safe_botlab(map, at(7, 5), 0.1));   // exactly 2 cells
  EXPECT_FALSE(waypoint_is_safe_botlab(map, at(6, 6), 0.1));  // sqrt(2) cells
  EXPECT_FALSE(waypoint_is_safe_botlab(map, at(5, 5), 0.0));  // on the occupied cell
  EXPECT_TRUE(waypoint_is_safe_botlab(map, at(0, 9), 0.1));
  EXPECT_TRUE(waypoint_is_safe_botlab(map, {1e12, 1e12}, 0.1));  // far outside: nothing occupied
  EXPECT_THROW(waypoint_is_safe_botlab(map, at(0, 0), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::planning
