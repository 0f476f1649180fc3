// The incremental distance grid update equals the full recomputation, cell for cell, after random
// edits of every kind: scattered flips, blobs revealed (unknown -> free, as exploration does),
// walls drawn across open space, obstacles removed, and maps with few obstacles.
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "botlab/planning/distance_grid.hpp"
#include "random_grids.hpp"

namespace botlab::planning {
namespace {

// Applies `edits` cell writes (value, index) to `map`, returns the touched indices (duplicates
// and unchanged values included: the update must accept any superset of the changes).
std::vector<std::size_t> apply_edits(OccupancyGrid& map, const std::vector<std::pair<std::size_t, CellOdds>>& edits) {
  std::vector<std::size_t> touched;
  for (const auto& [i, v] : edits) {
    map.mutable_cells()[i] = v;
    touched.push_back(i);
  }
  return touched;
}

std::vector<std::pair<std::size_t, CellOdds>> random_edits(const OccupancyGrid& map, std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_int_distribution<int> xs(0, map.width() - 1);
  std::uniform_int_distribution<int> ys(0, map.height() - 1);
  std::uniform_int_distribution<int> value(0, 2);
  const CellOdds values[3] = {-100, 0, 100};
  std::vector<std::pair<std::size_t, CellOdds>> edits;
  auto at = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width()) + static_cast<std::size_t>(x);
  };
  const int k = kind(rng);
  if (k == 0) {  // scattered cells of any value
    for (int i = 0; i < 20; ++i) edits.push_back({at(xs(rng), ys(rng)), values[value(rng)]});
  } else if (k == 1 || k == 2) {  // a blob revealed free (1) or filled occupied (2)
    const int cx = xs(rng), cy = ys(rng);
    std::uniform_int_distribution<int> r(1, 8);
    const int rad = r(rng);
    for (int y = cy - rad; y <= cy + rad; ++y) {
      for (int x = cx - rad; x <= cx + rad; ++x) {
        if (x < 0 || y < 0 || x >= map.width() || y >= map.height()) continue;
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > rad * rad) continue;
        edits.push_back({at(x, y), k == 1 ? CellOdds{-100} : CellOdds{100}});
      }
    }
  } else {  // a wall line across the map
    const int x0 = xs(rng), y0 = ys(rng), x1 = xs(rng), y1 = ys(rng);
    const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0)) + 1;
    for (int s = 0; s < steps; ++s) {
      const int x = x0 + (x1 - x0) * s / steps;
      const int y = y0 + (y1 - y0) * s / steps;
      edits.push_back({at(x, y), 100});
    }
  }
  return edits;
}

void expect_equal(const DistanceGrid& a, const DistanceGrid& b, const std::string& what) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      ASSERT_EQ(a.squared_cells({x, y}), b.squared_cells({x, y})) << what << " at " << x << "," << y;
      ASSERT_EQ(a.distance_m({x, y}), b.distance_m({x, y})) << what << " at " << x << "," << y;
    }
  }
}

TEST(DistanceGridUpdate, EqualsFullRecomputationAfterRandomEdits) {
  struct Case {
    int w, h;
    double p_occupied, p_unknown;
  };
  // Dense clutter, sparse obstacles (long distances, big affected regions), mostly unknown (a
  // map being explored), and a thin strip.
  const Case cases[] = {{60, 50, 0.10, 0.10}, {80, 70, 0.002, 0.0}, {70, 60, 0.02, 0.6}, {200, 7, 0.01, 0.1}};
  int incremental = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    for (const Case& c : cases) {
      OccupancyGrid map = test::random_grid(c.w, c.h, c.p_occupied, c.p_unknown, seed);
      DistanceGrid grid(map);
      std::mt19937 rng(seed * 7919);
      for (int round = 0; round < 25; ++round) {
        const std::vector<std::size_t> touched = apply_edits(map, random_edits(map, rng));
        const DistanceUpdateStats s = grid.update(map, touched);
        incremental += !s.full && s.flipped_cells > 0;
        expect_equal(grid, DistanceGrid(map),
                     "seed " + std::to_string(seed) + " map " + std::to_string(c.w) + "x" + std::to_string(c.h) +
                         " round " + std::to_string(round));
        if (HasFatalFailure()) return;
      }
    }
  }
  // Most updates were incremental (the property is about them, not the fallback).
  EXPECT_GT(incremental, 6 * 4 * 25 / 2);
}

TEST(DistanceGridUpdate, WorkIsLocalOnALargeMap) {
  // A 600 x 600 corridor world; revealing a small blob touches a window around it, not the map.
  OccupancyGrid map(600, 600, 0.05);
  for (int y = 0; y < 600; ++y) {
    for (int x = 0; x < 600; ++x)
      map.set_log_odds({x, y}, (x % 40 < 30 && y % 40 < 30) ? CellOdds{100} : CellOdds{-100});
  }
  DistanceGrid grid(map);
  std::vector<std::size_t> touched;
  for (int y = 300; y < 304; ++y) {
    for (int x = 300; x < 304; ++x) {
      map.set_log_odds({x, y}, -100);
      touched.push_back(static_cast<std::size_t>(y) * 600 + static_cast<std::size_t>(x));
    }
  }
  const DistanceUpdateStats s = grid.update(map, touched);
  EXPECT_FALSE(s.full);
  EXPECT_EQ(s.flipped_cells, 16u);
  EXPECT_LT(s.window_cells, 600u * 600u / 50u) << s.window_cells;
  expect_equal(grid, DistanceGrid(map), "corridor world");
}

TEST(DistanceGridUpdate, FallsBackWhenTheGeometryChangesOrNothingWasAnObstacle) {
  OccupancyGrid map = test::free_grid(30, 20);
  DistanceGrid grid(map);
  map.set_log_odds({5, 5}, 100);
  DistanceUpdateStats s = grid.update(map, {5 * 30 + 5});
  EXPECT_TRUE(s.full);  // the old map had no obstacle: every distance moves
  expect_equal(grid, DistanceGrid(map), "first obstacle");
  const OccupancyGrid bigger = test::random_grid(40, 20, 0.05, 0.1, 3);
  s = grid.update(bigger, {});
  EXPECT_TRUE(s.full);
  expect_equal(grid, DistanceGrid(bigger), "resized");
  s = grid.update(bigger, {});
  EXPECT_FALSE(s.full);
  EXPECT_EQ(s.flipped_cells, 0u);
  EXPECT_THROW(grid.update(bigger, {40u * 20u}), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::planning
