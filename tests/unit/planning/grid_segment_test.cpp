// Segment traversal: edge cases by hand, then soundness and tightness against an exact
// brute force (rational segment-square intersection) on many degenerate random segments.
#include "botlab/planning/grid_segment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace botlab::planning {
namespace {

using CellSet = std::set<std::pair<int, int>>;

const GridFrame kUnit{{0.0, 0.0}, 1.0};  // cell units = metres

std::vector<CellIndex> visited(Point2 a, Point2 b, const GridFrame& g = kUnit) {
  std::vector<CellIndex> out;
  for_each_segment_cell(g, a, b, [&](CellIndex c) {
    out.push_back(c);
    return true;
  });
  return out;
}

CellSet as_set(const std::vector<CellIndex>& cells) {
  CellSet s;
  for (auto c : cells) s.insert({c.x, c.y});
  return s;
}

TEST(GridSegment, SingleCell) {
  EXPECT_EQ(as_set(visited({0.2, 0.3}, {0.7, 0.9})), (CellSet{{0, 0}}));
  EXPECT_EQ(as_set(visited({3.5, 4.5}, {3.5, 4.5})), (CellSet{{3, 4}}));
}

TEST(GridSegment, AxisAlignedInOrder) {
  const auto cells = visited({0.5, 2.5}, {3.5, 2.5});
  ASSERT_EQ(cells.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(cells[i], (CellIndex{i, 2}));
  const auto back = visited({3.5, 2.5}, {0.5, 2.5});
  ASSERT_EQ(back.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back[i], (CellIndex{3 - i, 2}));
}

TEST(GridSegment, DiagonalThroughCornersVisitsSideCells) {
  // Centre to centre along the diagonal: passes exactly through (1,1) and (2,2).
  EXPECT_EQ(as_set(visited({0.5, 0.5}, {2.5, 2.5})), (CellSet{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}}));
  EXPECT_EQ(as_set(visited({1.5, 0.5}, {0.5, 1.5})), (CellSet{{1, 0}, {0, 0}, {1, 1}, {0, 1}}));
}

TEST(GridSegment, SteepLine) {
  // From (0.5, 0.5) to (1.5, 4.5): crosses x = 1 at y = 2.5, between cells (0,2) and (1,2).
  EXPECT_EQ(as_set(visited({0.5, 0.5}, {1.5, 4.5})), (CellSet{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {1, 3}, {1, 4}}));
}

TEST(GridSegment, AlongAGridLineTouchesBothSides) {
  EXPECT_EQ(as_set(visited({0.5, 2.0}, {2.5, 2.0})), (CellSet{{0, 2}, {1, 2}, {2, 2}, {0, 1}, {1, 1}, {2, 1}}));
  EXPECT_EQ(as_set(visited({1.0, 0.5}, {1.0, 1.5})), (CellSet{{1, 0}, {1, 1}, {0, 0}, {0, 1}}));
}

TEST(GridSegment, EndpointOnABoundary) {
  // Starts on the line x = 2 moving left: the first cell entered is column 1.
  EXPECT_EQ(as_set(visited({2.0, 0.5}, {1.5, 0.5})), (CellSet{{2, 0}, {1, 0}}));
  // Ends on the line x = 2 moving right: column 2 is the end point's cell.
  EXPECT_EQ(as_set(visited({1.5, 0.5}, {2.0, 0.5})), (CellSet{{1, 0}, {2, 0}}));
}

TEST(GridSegment, WorldGeometryAndEarlyStop) {
  const GridFrame g{{-1.0, -1.0}, 0.5};
  EXPECT_EQ(as_set(visited({-0.9, -0.9}, {0.1, -0.9}, g)), (CellSet{{0, 0}, {1, 0}, {2, 0}}));
  int calls = 0;
  const bool completed = for_each_segment_cell(g, {-0.9, -0.9}, {0.1, -0.9}, [&](CellIndex) { return ++calls < 2; });
  EXPECT_FALSE(completed);
  EXPECT_EQ(calls, 2);
}

// ---- brute force: rational arithmetic on coordinates that are multiples of 1/4 -------------

struct Frac {  // num / den, den > 0
  int64_t num;
  int64_t den;
};
bool less(Frac a, Frac b) { return a.num * b.den < b.num * a.den; }
bool less_eq(Frac a, Frac b) { return a.num * b.den <= b.num * a.den; }

// Does the closed unit square of cell (cx, cy) meet the open segment a -> b? Coordinates in
// quarter units (a4 = 4 * a). Liang-Barsky clipping with exact fractions.
bool square_meets_open_segment(int cx, int cy, int64_t ax4, int64_t ay4, int64_t bx4, int64_t by4) {
  Frac t0{0, 1}, t1{1, 1};
  const int64_t d[2] = {bx4 - ax4, by4 - ay4};
  const int64_t p[2] = {ax4, ay4};
  const int64_t lo[2] = {4 * int64_t{cx}, 4 * int64_t{cy}};
  for (int k = 0; k < 2; ++k) {
    const int64_t hi = lo[k] + 4;
    if (d[k] == 0) {
      if (p[k] < lo[k] || p[k] > hi) return false;
      continue;
    }
    Frac enter{lo[k] - p[k], d[k]}, leave{hi - p[k], d[k]};
    if (d[k] < 0) {
      enter = {p[k] - hi, -d[k]};
      leave = {p[k] - lo[k], -d[k]};
    }
    if (less(t0, enter)) t0 = enter;
    if (less(leave, t1)) t1 = leave;
  }
  // Non-empty intersection with the open interval (0, 1): t0 <= t1, t0 < 1, t1 > 0.
  return less_eq(t0, t1) && less(t0, Frac{1, 1}) && less(Frac{0, 1}, t1);
}

int floor4(int64_t v4) { return static_cast<int>(v4 >= 0 ? v4 / 4 : -((-v4 + 3) / 4)); }

TEST(GridSegment, SoundAndTightAgainstBruteForce) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> coord(-12, 36);  // quarter units: many corners and lines
  for (int trial = 0; trial < 4000; ++trial) {
    const int64_t ax4 = coord(rng), ay4 = coord(rng), bx4 = coord(rng), by4 = coord(rng);
    const Point2 a{ax4 / 4.0, ay4 / 4.0}, b{bx4 / 4.0, by4 / 4.0};
    const auto cells = visited(a, b);
    const CellSet got = as_set(cells);
    CellSet want{{floor4(ax4), floor4(ay4)}, {floor4(bx4), floor4(by4)}};
    for (int cy = -5; cy <= 10; ++cy) {
      for (int cx = -5; cx <= 10; ++cx) {
        if (square_meets_open_segment(cx, cy, ax4, ay4, bx4, by4)) want.insert({cx, cy});
      }
    }
    SCOPED_TRACE(::testing::Message() << "(" << a.x << "," << a.y << ") -> (" << b.x << "," << b.y << ")");
    // Sound: every touched cell is visited.
    for (const auto& c : want) ASSERT_TRUE(got.count(c)) << "missed " << c.first << "," << c.second;
    // Tight: nothing else, except cells sharing a start point that is a grid vertex.
    const bool a_is_vertex = ax4 % 4 == 0 && ay4 % 4 == 0;
    for (const auto& c : got) {
      if (want.count(c)) continue;
      const bool corner_cell = a_is_vertex && (c.first == ax4 / 4 || c.first == ax4 / 4 - 1) &&
                               (c.second == ay4 / 4 || c.second == ay4 / 4 - 1);
      ASSERT_TRUE(corner_cell) << "extra " << c.first << "," << c.second;
    }
    // In order: consecutive visits are the same cell or 8-neighbours.
    for (std::size_t i = 1; i < cells.size(); ++i) {
      ASSERT_LE(std::abs(cells[i].x - cells[i - 1].x), 1);
      ASSERT_LE(std::abs(cells[i].y - cells[i - 1].y), 1);
    }
  }
}

}  // namespace
}  // namespace botlab::planning
