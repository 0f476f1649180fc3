// Frontier extraction (Yamauchi 1997, BotLab's rules) on small hand-made grids.
#include <gtest/gtest.h>

#include <algorithm>

#include "ascii_grid.hpp"
#include "botlab/explore/frontiers.hpp"

namespace botlab::explore {
namespace {

using test::ascii_grid;

FrontierOptions no_minimum() {
  FrontierOptions o;
  o.min_length_m = 0.0;
  return o;
}

bool has_cell(const Frontier& f, CellIndex c) { return std::find(f.cells.begin(), f.cells.end(), c) != f.cells.end(); }

TEST(Frontiers, FreeCellsWithAnUnknownFourNeighbourFormOneFrontier) {
  // Free room open to unknown space on its right side.
  const OccupancyGrid g = ascii_grid({
      "######??",
      "#....???",
      "#....???",
      "#....???",
      "######??",
  });
  const auto frontiers = find_frontiers(g, no_minimum());
  ASSERT_EQ(frontiers.size(), 1u);
  const Frontier& f = frontiers[0];
  ASSERT_EQ(f.cells.size(), 3u);  // the column x = 4, rows y = 1..3
  for (int y = 1; y <= 3; ++y) EXPECT_TRUE(has_cell(f, {4, y}));
  EXPECT_NEAR(f.length_m, 0.15, 1e-12);
  EXPECT_NEAR(f.centroid.x, 4.5 * 0.05, 1e-12);
  EXPECT_NEAR(f.centroid.y, 2.5 * 0.05, 1e-12);
}

TEST(Frontiers, OnlyFourNeighboursCountAsUnknownContact) {
  // Cell (1, 1) touches unknown only diagonally (at (2, 2)): not a frontier cell. (1, 2) and
  // (2, 1) touch it through a side: they are.
  const OccupancyGrid g = ascii_grid({
      "####",
      "#..?",  // y = 2: (1,2) free, (2,2) free, (3,2) unknown
      "#..#",  // y = 1
      "####",
  });
  EXPECT_FALSE(is_frontier_cell(g, {1, 1}));
  EXPECT_FALSE(is_frontier_cell(g, {2, 1}));
  EXPECT_TRUE(is_frontier_cell(g, {2, 2}));
  EXPECT_FALSE(is_frontier_cell(g, {1, 2}));
  const OccupancyGrid diagonal_only = ascii_grid({
      "###",
      "#.#",
      "##?",
  });
  EXPECT_FALSE(is_frontier_cell(diagonal_only, {1, 1}));
  EXPECT_TRUE(find_frontiers(diagonal_only, no_minimum()).empty());
}

TEST(Frontiers, FrontierCellsTouchingDiagonallyAreOneFrontier) {
  // Two frontier cells meeting only at a corner are grouped (8-connectivity): a diagonal edge
  // of the known area is one frontier, not a row of single cells.
  const OccupancyGrid g = ascii_grid({
      "#???",
      "#.??",
      "#..?",
      "####",
  });
  // Frontier cells: (1, 2) (unknown above and right) and (2, 1) (unknown right and above).
  EXPECT_TRUE(is_frontier_cell(g, {1, 2}));
  EXPECT_TRUE(is_frontier_cell(g, {2, 1}));
  EXPECT_FALSE(is_frontier_cell(g, {1, 1}));
  const auto frontiers = find_frontiers(g, no_minimum());
  ASSERT_EQ(frontiers.size(), 1u);
  EXPECT_EQ(frontiers[0].cells.size(), 2u);
}

TEST(Frontiers, SeparateGroupsAreSeparateFrontiersInRowMajorOrder) {
  const OccupancyGrid g = ascii_grid({
      "?####?",
      "?....?",
      "######",
  });
  const auto frontiers = find_frontiers(g, no_minimum());
  ASSERT_EQ(frontiers.size(), 2u);
  EXPECT_TRUE(has_cell(frontiers[0], {1, 1}));
  EXPECT_TRUE(has_cell(frontiers[1], {4, 1}));
}

TEST(Frontiers, MinimumLengthDropsShortFrontiers) {
  const OccupancyGrid g = ascii_grid({
      "######??",
      "#....???",
      "#....???",
      "#....???",
      "######??",
  });
  FrontierOptions o;
  o.min_length_m = 0.15;  // exactly 3 cells of 0.05 m: kept
  EXPECT_EQ(find_frontiers(g, o).size(), 1u);
  o.min_length_m = 0.2;  // BotLab-sized minimum: dropped
  EXPECT_TRUE(find_frontiers(g, o).empty());
}

TEST(Frontiers, TheMapEdgeIsNotUnknown) {
  const OccupancyGrid g = ascii_grid({
      "....",
      "....",
  });
  EXPECT_TRUE(find_frontiers(g, no_minimum()).empty());
}

TEST(Frontiers, BadOptionsAreRefused) {
  FrontierOptions o;
  o.min_length_m = -1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  EXPECT_THROW(find_frontiers(OccupancyGrid(2, 2, 0.05), o), std::invalid_argument);
}

TEST(UnknownHoles, SmallHolesAreFilledAndLargeRegionsKept) {
  OccupancyGrid g = ascii_grid({
      "???????",
      "???????",
      "#.....#",
      "#.?...#",  // one-cell hole at (2, 2)
      "#...??#",  // two-cell hole at (4, 1), (5, 1)
      "#######",
  });
  const std::size_t filled = fill_unknown_holes(g, 2);
  EXPECT_EQ(filled, 3u);
  EXPECT_LT(g.log_odds({2, 2}), 0);
  EXPECT_LT(g.log_odds({4, 1}), 0);
  EXPECT_EQ(g.log_odds({0, 5}), 0);  // the open unknown region (14 cells) stays
  // With the holes filled, the only frontier is the top edge of the room.
  const auto frontiers = find_frontiers(g, no_minimum());
  ASSERT_EQ(frontiers.size(), 1u);
  for (const CellIndex& c : frontiers[0].cells) EXPECT_EQ(c.y, 3);
}

TEST(UnknownHoles, AOneCellHoleWouldOtherwiseBeAFrontierOfFourCells) {
  OccupancyGrid g = ascii_grid({
      "#####",
      "#...#",
      "#.?.#",
      "#...#",
      "#####",
  });
  FrontierOptions o;
  o.min_length_m = 0.2;
  ASSERT_EQ(find_frontiers(g, o).size(), 1u);  // the 4 cells around the hole: 0.2 m
  EXPECT_EQ(fill_unknown_holes(g, 0), 0u);     // 0 turns filling off
  EXPECT_EQ(fill_unknown_holes(g, 9), 1u);
  EXPECT_TRUE(find_frontiers(g, o).empty());
  EXPECT_THROW(fill_unknown_holes(g, 9, 0), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::explore
