// Grid traversal: edge cases by hand for both corner rules (single cell, axis-aligned, diagonal
// through corners, steep, shallow, negative, on grid lines, endpoints on boundaries, unbounded,
// early stop, entry fractions), then both rules against an exact rational brute force on many
// degenerate random segments.
#include "botlab/common/grid_traversal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace botlab {
namespace {

using Cells = std::vector<std::pair<int, int>>;
using CellSet = std::set<std::pair<int, int>>;

const GridFrame kUnit{{0.0, 0.0}, 1.0};  // cell units = metres

Cells exact(Point2 a, Point2 b, const GridFrame& frame = kUnit) {
  Cells out;
  for (const CellIndex& c : cells_on_segment(frame, a, b, CornerRule::kExact)) out.emplace_back(c.x, c.y);
  return out;
}

CellSet supercover(Point2 a, Point2 b, const GridFrame& frame = kUnit) {
  CellSet out;
  for (const CellIndex& c : cells_on_segment(frame, a, b, CornerRule::kSupercover)) out.insert({c.x, c.y});
  return out;
}

// kExact's promises: first and last cells, 4-connected steps, no repeats, exact length.
void expect_exact_well_formed(const GridFrame& frame, Point2 a, Point2 b) {
  const auto cells = cells_on_segment(frame, a, b, CornerRule::kExact);
  CellIndex first, last;
  ASSERT_TRUE(frame.cell_containing(a, first));
  ASSERT_TRUE(frame.cell_containing(b, last));
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.front(), first);
  EXPECT_EQ(cells.back(), last);
  EXPECT_EQ(cells.size(), static_cast<std::size_t>(std::abs(last.x - first.x) + std::abs(last.y - first.y) + 1));
  for (std::size_t i = 1; i < cells.size(); ++i) {
    EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(cells[i], cells[j]);
  }
}

TEST(GridTraversal, SingleCellSegmentVisitsOnlyThatCell) {
  EXPECT_EQ(exact({2.2, 3.3}, {2.8, 3.9}), (Cells{{2, 3}}));
  EXPECT_EQ(exact({2.5, 3.5}, {2.5, 3.5}), (Cells{{2, 3}}));
  EXPECT_EQ(supercover({0.2, 0.3}, {0.7, 0.9}), (CellSet{{0, 0}}));
  EXPECT_EQ(supercover({3.5, 4.5}, {3.5, 4.5}), (CellSet{{3, 4}}));
}

TEST(GridTraversal, AxisAlignedRaysStepOneAxisInOrder) {
  EXPECT_EQ(exact({0.5, 0.5}, {3.5, 0.5}), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  EXPECT_EQ(exact({0.5, 2.5}, {0.5, -0.5}), (Cells{{0, 2}, {0, 1}, {0, 0}, {0, -1}}));
  const auto back = cells_on_segment(kUnit, {3.5, 2.5}, {0.5, 2.5}, CornerRule::kSupercover);
  ASSERT_EQ(back.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back[i], (CellIndex{3 - i, 2}));
}

TEST(GridTraversal, DiagonalThroughCornersStepsXFirstOrVisitsBothSides) {
  EXPECT_EQ(exact({0.5, 0.5}, {2.5, 2.5}), (Cells{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}}));
  EXPECT_EQ(exact({1.5, 0.5}, {0.5, 1.5}), (Cells{{1, 0}, {0, 0}, {0, 1}}));
  EXPECT_EQ(supercover({0.5, 0.5}, {2.5, 2.5}), (CellSet{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}}));
  EXPECT_EQ(supercover({1.5, 0.5}, {0.5, 1.5}), (CellSet{{1, 0}, {0, 0}, {1, 1}, {0, 1}}));
}

TEST(GridTraversal, SteepRayStepsMostlyInY) {
  EXPECT_EQ(exact({0.2, 0.1}, {0.9, 5.9}), (Cells{{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}}));
  // Crosses x = 1 at y = 2.03.
  EXPECT_EQ(exact({0.9, 0.1}, {1.2, 5.9}), (Cells{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {1, 3}, {1, 4}, {1, 5}}));
  // Crosses x = 1 at y = 2.5, between cells (0, 2) and (1, 2).
  EXPECT_EQ(supercover({0.5, 0.5}, {1.5, 4.5}), (CellSet{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {1, 3}, {1, 4}}));
}

TEST(GridTraversal, ShallowRayMatchesTheLineItCrosses) {
  // y = 0.5 + 0.25 x from x = 0.5 to 7.5: crosses y = 1 at x = 2, y = 2 at x = 6.
  EXPECT_EQ(exact({0.5, 0.625}, {7.5, 2.375}),
            (Cells{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {3, 1}, {4, 1}, {5, 1}, {6, 1}, {6, 2}, {7, 2}}));
}

TEST(GridTraversal, NegativeDirectionsAndNegativeCells) {
  EXPECT_EQ(exact({0.5, 0.5}, {-1.5, -0.5}), (Cells{{0, 0}, {-1, 0}, {-1, -1}, {-2, -1}}));
  expect_exact_well_formed(kUnit, {3.7, 2.2}, {-4.1, -6.3});
}

TEST(GridTraversal, AlongAGridLineExactTakesTheFloorSideSupercoverBoth) {
  EXPECT_EQ(exact({0.5, 2.0}, {2.5, 2.0}), (Cells{{0, 2}, {1, 2}, {2, 2}}));
  EXPECT_EQ(supercover({0.5, 2.0}, {2.5, 2.0}), (CellSet{{0, 2}, {1, 2}, {2, 2}, {0, 1}, {1, 1}, {2, 1}}));
  EXPECT_EQ(supercover({1.0, 0.5}, {1.0, 1.5}), (CellSet{{1, 0}, {1, 1}, {0, 0}, {0, 1}}));
}

TEST(GridTraversal, EndpointsOnCellBoundaries) {
  // A start on x = 1 moving left belongs to the cell right of the line, then steps at once.
  EXPECT_EQ(exact({1.0, 0.5}, {-0.5, 0.5}), (Cells{{1, 0}, {0, 0}, {-1, 0}}));
  EXPECT_EQ(supercover({2.0, 0.5}, {1.5, 0.5}), (CellSet{{2, 0}, {1, 0}}));
  // An end on x = 2 moving right: column 2 is the end point's cell.
  EXPECT_EQ(exact({1.5, 0.5}, {2.0, 0.5}), (Cells{{1, 0}, {2, 0}}));
  EXPECT_EQ(supercover({1.5, 0.5}, {2.0, 0.5}), (CellSet{{1, 0}, {2, 0}}));
  // An end exactly on a vertex: kExact steps x first; kSupercover goes there directly (the
  // side cells only touch the excluded end point).
  EXPECT_EQ(exact({1.5, 0.5}, {2.0, 1.0}), (Cells{{1, 0}, {2, 0}, {2, 1}}));
  EXPECT_EQ(supercover({1.5, 0.5}, {2.0, 1.0}), (CellSet{{1, 0}, {2, 1}}));
}

TEST(GridTraversal, WellFormedForManyDirectionsOnARealGridFrame) {
  const GridFrame frame{{-5.0, -5.0}, 0.05};
  for (int k = 0; k < 360; k += 7) {
    const double a = k * kPi / 180.0;
    expect_exact_well_formed(frame, {0.013, -0.021}, {0.013 + 4.3 * std::cos(a), -0.021 + 4.3 * std::sin(a)});
  }
  const GridFrame coarse{{-1.0, -1.0}, 0.5};
  EXPECT_EQ(supercover({-0.9, -0.9}, {0.1, -0.9}, coarse), (CellSet{{0, 0}, {1, 0}, {2, 0}}));
}

TEST(GridTraversal, NonFiniteOrHugePointsVisitNothingAndSaySo) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (CornerRule rule : {CornerRule::kExact, CornerRule::kSupercover}) {
    EXPECT_TRUE(cells_on_segment(kUnit, {0.0, 0.0}, {nan, 1.0}, rule).empty());
    EXPECT_TRUE(cells_on_segment(kUnit, {0.0, 0.0}, {1e12, 1.0}, rule).empty());
    int calls = 0;
    EXPECT_EQ(traverse_segment(kUnit, {std::numeric_limits<double>::infinity(), 0.0}, {1.0, 1.0}, rule,
                               [&](CellIndex) { ++calls; }),
              TraversalEnd::kUnbounded);
    EXPECT_EQ(calls, 0);
  }
}

TEST(GridTraversal, VisitorReturningFalseStopsEarly) {
  const GridFrame g{{-1.0, -1.0}, 0.5};
  int calls = 0;
  const TraversalEnd end =
      traverse_segment(g, {-0.9, -0.9}, {0.1, -0.9}, CornerRule::kSupercover, [&](CellIndex) { return ++calls < 2; });
  EXPECT_EQ(end, TraversalEnd::kStopped);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(traverse_segment(g, {-0.9, -0.9}, {0.1, -0.9}, CornerRule::kExact, [](CellIndex) { return true; }),
            TraversalEnd::kComplete);
}

TEST(GridTraversal, EntryFractionsAreWhereTheSegmentEntersEachCell) {
  // From (0.5, 0.5) to (4.5, 2.5): enters x = 1 at 1/8, y = 1 at 1/4, x = 2 at 3/8, ...
  std::vector<double> fractions;
  Cells cells;
  traverse_segment(kUnit, {0.5, 0.5}, {4.5, 2.5}, CornerRule::kExact, [&](CellIndex c, double f) {
    cells.emplace_back(c.x, c.y);
    fractions.push_back(f);
  });
  EXPECT_EQ(cells, (Cells{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}, {3, 2}, {4, 2}}));
  const std::vector<double> want{0.0, 0.125, 0.25, 0.375, 0.625, 0.75, 0.875};
  ASSERT_EQ(fractions.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_DOUBLE_EQ(fractions[i], want[i]) << i;
}

// ---- brute force: rational arithmetic on coordinates that are multiples of 1/4 -------------

struct Frac {  // num / den, den > 0
  int64_t num;
  int64_t den;
};
bool less(Frac a, Frac b) { return a.num * b.den < b.num * a.den; }
bool less_eq(Frac a, Frac b) { return a.num * b.den <= b.num * a.den; }

// The parameter interval [t0, t1] in which segment a -> b (quarter units, a4 = 4 * a) lies in
// cell (cx, cy)'s closed square (open: its interior); false when empty. Liang-Barsky clipping.
bool clip(int cx, int cy, int64_t ax4, int64_t ay4, int64_t bx4, int64_t by4, bool open_square, Frac& t0, Frac& t1) {
  t0 = {0, 1};
  t1 = {1, 1};
  const int64_t d[2] = {bx4 - ax4, by4 - ay4};
  const int64_t p[2] = {ax4, ay4};
  const int64_t lo[2] = {4 * int64_t{cx}, 4 * int64_t{cy}};
  for (int k = 0; k < 2; ++k) {
    const int64_t hi = lo[k] + 4;
    if (d[k] == 0) {
      if (open_square ? (p[k] <= lo[k] || p[k] >= hi) : (p[k] < lo[k] || p[k] > hi)) return false;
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
  return open_square ? less(t0, t1) : less_eq(t0, t1);
}

// The closed square meets the open segment (parameters in (0, 1)).
bool square_meets_open_segment(int cx, int cy, int64_t ax4, int64_t ay4, int64_t bx4, int64_t by4) {
  Frac t0, t1;
  return clip(cx, cy, ax4, ay4, bx4, by4, false, t0, t1) && less(t0, Frac{1, 1}) && less(Frac{0, 1}, t1);
}

// The open segment crosses the square's interior.
bool interior_crossed(int cx, int cy, int64_t ax4, int64_t ay4, int64_t bx4, int64_t by4) {
  Frac t0, t1;
  return clip(cx, cy, ax4, ay4, bx4, by4, true, t0, t1);
}

// The closed square meets the closed segment.
bool square_meets_segment(int cx, int cy, int64_t ax4, int64_t ay4, int64_t bx4, int64_t by4) {
  Frac t0, t1;
  return clip(cx, cy, ax4, ay4, bx4, by4, false, t0, t1);
}

int floor4(int64_t v4) { return static_cast<int>(v4 >= 0 ? v4 / 4 : -((-v4 + 3) / 4)); }

struct RandomSegment {
  int64_t ax4, ay4, bx4, by4;
  Point2 a() const { return {ax4 / 4.0, ay4 / 4.0}; }
  Point2 b() const { return {bx4 / 4.0, by4 / 4.0}; }
};

template <class Check>
void for_random_segments(Check check) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> coord(-12, 36);  // quarter units: many corners and lines
  for (int trial = 0; trial < 4000; ++trial) {
    const RandomSegment s{coord(rng), coord(rng), coord(rng), coord(rng)};
    SCOPED_TRACE(::testing::Message() << "(" << s.a().x << "," << s.a().y << ") -> (" << s.b().x << "," << s.b().y
                                      << ")");
    check(s);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(GridTraversal, SupercoverIsSoundAndTightAgainstBruteForce) {
  for_random_segments([](const RandomSegment& s) {
    const auto cells = cells_on_segment(kUnit, s.a(), s.b(), CornerRule::kSupercover);
    CellSet got;
    for (const CellIndex& c : cells) got.insert({c.x, c.y});
    CellSet want{{floor4(s.ax4), floor4(s.ay4)}, {floor4(s.bx4), floor4(s.by4)}};
    for (int cy = -5; cy <= 10; ++cy) {
      for (int cx = -5; cx <= 10; ++cx) {
        if (square_meets_open_segment(cx, cy, s.ax4, s.ay4, s.bx4, s.by4)) want.insert({cx, cy});
      }
    }
    // Sound: every touched cell is visited.
    for (const auto& c : want) ASSERT_TRUE(got.count(c)) << "missed " << c.first << "," << c.second;
    // Tight: nothing else, except cells sharing a start point that is a grid vertex.
    const bool a_is_vertex = s.ax4 % 4 == 0 && s.ay4 % 4 == 0;
    for (const auto& c : got) {
      if (want.count(c)) continue;
      const bool corner_cell = a_is_vertex && (c.first == s.ax4 / 4 || c.first == s.ax4 / 4 - 1) &&
                               (c.second == s.ay4 / 4 || c.second == s.ay4 / 4 - 1);
      ASSERT_TRUE(corner_cell) << "extra " << c.first << "," << c.second;
    }
    // In order: consecutive visits are the same cell or 8-neighbours.
    for (std::size_t i = 1; i < cells.size(); ++i) {
      ASSERT_LE(std::abs(cells[i].x - cells[i - 1].x), 1);
      ASSERT_LE(std::abs(cells[i].y - cells[i - 1].y), 1);
    }
  });
}

TEST(GridTraversal, ExactVisitsEveryCrossedInteriorAndOnlyTouchedCells) {
  for_random_segments([](const RandomSegment& s) {
    expect_exact_well_formed(kUnit, s.a(), s.b());
    CellSet got;
    for (const CellIndex& c : cells_on_segment(kUnit, s.a(), s.b(), CornerRule::kExact)) got.insert({c.x, c.y});
    for (int cy = -5; cy <= 10; ++cy) {
      for (int cx = -5; cx <= 10; ++cx) {
        if (interior_crossed(cx, cy, s.ax4, s.ay4, s.bx4, s.by4)) {
          ASSERT_TRUE(got.count({cx, cy})) << "missed " << cx << "," << cy;
        }
      }
    }
    for (const auto& c : got) {
      ASSERT_TRUE(square_meets_segment(c.first, c.second, s.ax4, s.ay4, s.bx4, s.by4))
          << "untouched " << c.first << "," << c.second;
    }
  });
}

// The one-loop kExact traversal (run_exact, what cells_on_segment and the mapper use) yields the
// generator's cells in the generator's order, on the degenerate random segments and on a real
// grid frame with arbitrary endpoints.
TEST(GridTraversal, RunExactMatchesTheGenerator) {
  auto by_generator = [](const GridFrame& frame, Point2 a, Point2 b) {
    Cells out;
    SegmentTraversal t(frame, a, b, CornerRule::kExact);
    TraversedCell c;
    while (t.next(c)) out.emplace_back(c.cell.x, c.cell.y);
    return out;
  };
  for_random_segments(
      [&](const RandomSegment& s) { ASSERT_EQ(exact(s.a(), s.b()), by_generator(kUnit, s.a(), s.b())); });
  const GridFrame frame{{-3.21, 4.05}, 0.05};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const Point2 a{coordinate(rng), coordinate(rng)}, b{coordinate(rng), coordinate(rng)};
    ASSERT_EQ(exact(a, b, frame), by_generator(frame, a, b)) << i;
  }
}

}  // namespace
}  // namespace botlab
