#include "botlab/slam/occupancy_mapper.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "botlab/common/random.hpp"

namespace botlab::slam {
namespace {

OccupancyGrid unit_grid() { return OccupancyGrid(10, 10, 1.0, {0.0, 0.0}); }

OccupancyMapperOptions odds(int hit, int miss) {
  OccupancyMapperOptions o;
  o.hit_odds = hit;
  o.miss_odds = miss;
  return o;
}

TEST(OccupancyMapper, HitCellGainsHitOddsCellsAlongTheRayLoseMissOdds) {
  OccupancyGrid grid = unit_grid();
  OccupancyMapper mapper(odds(3, 1));
  const MapUpdateStats s = mapper.update(grid, {{{0.5, 0.5}, {4.5, 0.5}, true}});
  for (int x = 0; x < 4; ++x) EXPECT_EQ(grid.log_odds({x, 0}), -1) << x;
  EXPECT_EQ(grid.log_odds({4, 0}), 3);
  EXPECT_EQ(grid.log_odds({5, 0}), 0);
  EXPECT_EQ(s.cells_hit, 1u);
  EXPECT_EQ(s.cells_missed, 4u);
  EXPECT_EQ(s.occupied_flips, 1u);
}

TEST(OccupancyMapper, OneUpdatePerCellPerScanAndHitsWin) {
  OccupancyGrid grid = unit_grid();
  OccupancyMapper mapper(odds(3, 1));
  // Three rays through cell (2, 0): one ends there, two pass through it; two rays share (0, 0).
  const std::vector<ScanRay> rays{
      {{0.5, 0.5}, {4.5, 0.5}, true}, {{0.5, 0.5}, {2.5, 0.5}, true}, {{0.5, 0.2}, {5.5, 0.2}, true}};
  mapper.update(grid, rays);
  EXPECT_EQ(grid.log_odds({0, 0}), -1);  // passed by three rays, changed once
  EXPECT_EQ(grid.log_odds({1, 0}), -1);
  EXPECT_EQ(grid.log_odds({2, 0}), 3);  // a hit beats the misses of the same scan
  EXPECT_EQ(grid.log_odds({4, 0}), 3);  // hit by one ray, passed by another
  EXPECT_EQ(grid.log_odds({3, 0}), -1);
  EXPECT_EQ(grid.log_odds({5, 0}), 3);
  // The next scan updates the same cells again, once each.
  mapper.update(grid, rays);
  EXPECT_EQ(grid.log_odds({0, 0}), -2);
  EXPECT_EQ(grid.log_odds({2, 0}), 6);
}

TEST(OccupancyMapper, ValuesClampAtPlusMinus127) {
  OccupancyGrid grid = unit_grid();
  OccupancyMapper mapper(odds(100, 100));
  for (int i = 0; i < 5; ++i) mapper.update(grid, {{{0.5, 0.5}, {2.5, 0.5}, true}});
  EXPECT_EQ(grid.log_odds({2, 0}), 127);
  EXPECT_EQ(grid.log_odds({0, 0}), -127);
}

TEST(OccupancyMapper, FreeSpaceRayMissesItsEndCellToo) {
  OccupancyGrid grid = unit_grid();
  OccupancyMapper mapper;
  mapper.update(grid, {{{0.5, 0.5}, {3.5, 0.5}, false}});
  for (int x = 0; x <= 3; ++x) EXPECT_EQ(grid.log_odds({x, 0}), -1) << x;
}

TEST(OccupancyMapper, RaysLeavingTheGridAreCutAtItsEdge) {
  OccupancyGrid grid = unit_grid();
  OccupancyMapper mapper;
  const MapUpdateStats s = mapper.update(grid, {{{8.5, 0.5}, {14.5, 0.5}, true}});
  EXPECT_EQ(grid.log_odds({9, 0}), -1);
  EXPECT_EQ(s.cells_hit, 0u);
  EXPECT_EQ(s.cells_missed, 2u);
}

TEST(OccupancyMapper, RefusesOddsOutsideOneTo127AndBadMargins) {
  EXPECT_THROW(OccupancyMapper(odds(0, 1)), std::invalid_argument);
  EXPECT_THROW(OccupancyMapper(odds(3, 128)), std::invalid_argument);
  OccupancyMapperOptions o;
  o.boundary_margin_m = -0.01;
  EXPECT_THROW(OccupancyMapper{o}, std::invalid_argument);
  o.boundary_margin_m = 1.0;
  EXPECT_THROW(OccupancyMapper{o}, std::invalid_argument);
  o = {};
  o.boundary_margin_max_cells = 1.5;
  EXPECT_THROW(OccupancyMapper{o}, std::invalid_argument);
  o = {};
  o.boundary_margin_noise_factor = -1.0;
  EXPECT_THROW(OccupancyMapper{o}, std::invalid_argument);
}

// The endpoint rule, one ray at a time on 1 m cells with a 0.2 m margin.
TEST(OccupancyMapper, EndpointNearItsCellsFarSideHitsTheCellBeyondAndLeavesItsOwn) {
  OccupancyMapperOptions o;
  o.boundary_margin_m = 0.2;
  OccupancyMapper mapper(o);
  OccupancyGrid grid = unit_grid();
  // Ends 0.1 m before the side x = 4: the hit goes to (4, 0); (3, 0) is left alone.
  MapUpdateStats s = mapper.update(grid, {{{0.5, 0.5}, {3.9, 0.5}, true}});
  for (int x = 0; x < 3; ++x) EXPECT_EQ(grid.log_odds({x, 0}), -1) << x;
  EXPECT_EQ(grid.log_odds({3, 0}), 0);
  EXPECT_EQ(grid.log_odds({4, 0}), 3);
  EXPECT_EQ(s.hits_moved_beyond, 1u);
  EXPECT_DOUBLE_EQ(s.boundary_margin_m, 0.2);
  // Ends in the middle of its cell: that cell is hit, as without a margin.
  OccupancyGrid other = unit_grid();
  s = mapper.update(other, {{{0.5, 0.5}, {3.5, 0.5}, true}});
  EXPECT_EQ(other.log_odds({3, 0}), 3);
  EXPECT_EQ(other.log_odds({4, 0}), 0);
  EXPECT_EQ(s.hits_moved_beyond, 0u);
  // The margin is measured along the ray: a diagonal ray ending 0.1 m (along x) before x = 4 is
  // 0.14 m from that side along the ray, and still inside the margin.
  OccupancyGrid diagonal = unit_grid();
  mapper.update(diagonal, {{{0.5, 0.5}, {3.9, 3.9}, true}});
  EXPECT_EQ(diagonal.log_odds({3, 3}), 0);
  EXPECT_EQ(diagonal.log_odds({4, 4}), 3);
}

// The wall-face bug. A wall whose face lies on a cell boundary (every simulated wall), seen
// square-on from 1 m by a row of rays whose ranges carry 1 cm noise: with BotLab's rule the free
// cell in front of the face ends up occupied (about half the endpoints fall in it and a hit
// outweighs a miss three to one); with a 2.5 cm margin it stays free and the wall cell is the
// occupied one.
TEST(OccupancyMapper, WallFaceOnACellBoundaryDoesNotThickenTheWallWithAMargin) {
  constexpr double kCell = 0.05, kFaceX = 1.0, kNoise = 0.01;
  auto run = [&](double margin_m) {
    OccupancyMapperOptions o;
    o.boundary_margin_m = margin_m;
    OccupancyMapper mapper(o);
    OccupancyGrid grid(40, 20, kCell, {0.0, -0.5});  // x in [0, 2), y in [-0.5, 0.5)
    Rng rng(7);
    auto noise = [&](Rng& r) { return r.gaussian(kNoise); };
    for (int scan = 0; scan < 100; ++scan) {
      std::vector<ScanRay> rays;
      for (int k = -10; k <= 10; ++k) {
        const Point2 origin{0.0125, 0.0};
        const double y_at_face = 0.02 * k;  // rays fan out to points 2 cm apart on the face
        const double dx = kFaceX - origin.x, dy = y_at_face;
        const double range = std::hypot(dx, dy);
        // The true range ends on the face; the noisy one before or beyond it.
        const double measured = range + noise(rng);
        rays.push_back({origin, {origin.x + dx * measured / range, origin.y + dy * measured / range}, true});
      }
      mapper.update(grid, rays);
    }
    return grid;
  };
  const int front = static_cast<int>(std::floor(kFaceX / kCell)) - 1;  // cell x in [0.95, 1.00)
  const int wall = front + 1;                                          // cell x in [1.00, 1.05)
  int thick = 0, thin_front_free = 0, thin_wall_occupied = 0;
  const OccupancyGrid botlab = run(0.0), margin = run(0.025);
  for (int y = 6; y < 14; ++y) {  // the rows the rays reach square-on (|y| < 0.2 m)
    thick += botlab.log_odds({front, y}) > 0;
    thin_front_free += margin.log_odds({front, y}) < 0;
    thin_wall_occupied += margin.log_odds({wall, y}) > 0;
  }
  EXPECT_GE(thick, 6);               // the bug, as BotLab's rule has it
  EXPECT_EQ(thin_front_free, 8);     // fixed: every front cell free
  EXPECT_EQ(thin_wall_occupied, 8);  // and every wall cell occupied
}

// The automatic margin follows the range noise estimated from the scans, up to its cap.
TEST(OccupancyMapper, AutomaticMarginIsTheNoiseFactorTimesTheEstimatedRangeNoiseCapped) {
  auto margin_for = [](double noise_m) {
    OccupancyMapperOptions o;
    o.auto_boundary_margin = true;
    OccupancyMapper mapper(o);
    OccupancyGrid grid(100, 100, 0.05, {-2.5, -2.5});
    Rng rng(3);
    auto noise = [&](Rng& r) { return r.gaussian(noise_m); };
    MapUpdateStats first = mapper.update(grid, {});
    EXPECT_EQ(first.boundary_margin_m, 0.0);  // no samples yet: BotLab's rule
    for (int scan = 0; scan < 20; ++scan) {
      std::vector<ScanRay> rays;
      for (int k = 0; k < 200; ++k) {  // a wall at x = 1.5, rays 1 cm apart on it
        const double y = -1.0 + 0.01 * k, range = std::hypot(1.5, y), r = range + noise(rng);
        rays.push_back({{0.0, 0.0}, {1.5 * r / range, y * r / range}, true});
      }
      mapper.update(grid, rays);
    }
    return mapper.boundary_margin_m(0.05);
  };
  EXPECT_NEAR(margin_for(0.004), 2.5 * 0.004, 0.1 * 2.5 * 0.004);
  EXPECT_DOUBLE_EQ(margin_for(0.03), 0.025);  // capped at half a 5 cm cell
}

TEST(OccupancyMapper, StateFlipsListEveryCellWhoseStateChangedOnce) {
  // States: free (< 0), unknown (0 .. obstacle_min - 1), obstacle (>= obstacle_min); random
  // scans over a map with values near both boundaries.
  for (const int obstacle_min : {1, 4}) {
    Rng rng(static_cast<uint64_t>(obstacle_min));
    OccupancyGrid grid(40, 30, 0.1, {0.0, 0.0});
    for (auto& c : grid.mutable_cells()) c = static_cast<CellOdds>(static_cast<int>(rng.below(9)) - 4);
    OccupancyMapperOptions o = odds(3, 1);
    o.obstacle_min_log_odds = obstacle_min;
    OccupancyMapper mapper(o);
    auto state = [obstacle_min](int v) { return v < 0 ? -1 : v >= obstacle_min ? 1 : 0; };
    for (int scan = 0; scan < 20; ++scan) {
      std::vector<ScanRay> rays;
      const Point2 origin{rng.uniform(0.5, 3.5), rng.uniform(0.5, 2.5)};
      for (int i = 0; i < 60; ++i) {
        const double a = rng.uniform(0.0, 2.0 * kPi), r = rng.uniform(0.2, 4.0);
        rays.push_back({origin, {origin.x + r * std::cos(a), origin.y + r * std::sin(a)}, rng.uniform01() < 0.7});
      }
      const OccupancyGrid before = grid;
      const MapUpdateStats s = mapper.update(grid, rays);
      std::vector<int> listed(grid.num_cells(), 0);
      for (const CellIndex& c : s.state_flips) {
        ASSERT_TRUE(grid.contains(c));
        ++listed[static_cast<std::size_t>(c.y * grid.width() + c.x)];
      }
      for (int y = 0; y < grid.height(); ++y) {
        for (int x = 0; x < grid.width(); ++x) {
          const bool flipped = state(before.log_odds({x, y})) != state(grid.log_odds({x, y}));
          EXPECT_EQ(listed[static_cast<std::size_t>(y * grid.width() + x)], flipped ? 1 : 0) << x << "," << y;
        }
      }
    }
  }
}

}  // namespace
}  // namespace botlab::slam
