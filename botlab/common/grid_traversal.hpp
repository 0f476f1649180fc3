#pragma once
// The grid cells a line segment passes through, by exact grid traversal: J. Amanatides and
// A. Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987. The one
// ray-stepping primitive of the host code (the SLAM mapper's rays, the planner's clearance
// checks); the simulator's lidar has its own first-wall caster for speed (sim/lib/grid_ray.hpp).
//
// Cells are placed by GridFrame (occupancy_grid.hpp: cell (x, y) covers origin + [x, x+1) x
// [y, y+1) cells, by floor division). Grid-line crossings are ordered by comparing cross products (n_x * |dy|
// against n_y * |dx|) rather than accumulated ray parameters, so a segment between cell centres
// (coordinates k + 0.5 in cell units) is classified exactly.
//
// Promises, for both corner rules:
//  - the first cell is the one containing `start`, the last the one containing `end`;
//  - every cell whose interior the segment crosses is visited, in order along the segment,
//    consecutive cells being the same cell or 8-neighbours;
//  - cells outside any grid are visited too (the visitor decides what they mean);
//  - an endpoint without a cell (GridFrame: not finite, or 2^30 cells or more from the origin)
//    visits nothing (the traversal reports kUnbounded).
// The corner rule decides the degenerate cases:
//  - kExact (ray casting, mapping): each cell once, each 4-connected to the previous one, exactly
//    |dx| + |dy| + 1 cells (dx, dy between the end cells); where the segment passes exactly
//    through a cell corner it steps in x first; a segment along a grid line visits the cells on
//    the floor side only.
//  - kSupercover (clearance certificates): where the segment passes exactly through a corner
//    (including starting there) both cells beside it are visited before the cell beyond; a
//    segment running along a grid line visits the cells on both sides. Every cell whose closed
//    square meets the open segment is visited (a cell may come twice at degenerate crossings).
#include <cstdint>
#include <type_traits>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab {

enum class CornerRule { kExact, kSupercover };

enum class TraversalEnd {
  kComplete,   // every cell was visited
  kStopped,    // the visitor returned false
  kUnbounded,  // an endpoint is not finite or too far: nothing visited
};

struct TraversedCell {
  CellIndex cell;
  double entry_fraction = 0.0;  // where along the segment (0 at start, 1 at end) it is entered
};

// The traversal as a generator: next() yields the cells one by one.
class SegmentTraversal {
 public:
  SegmentTraversal(const GridFrame& frame, Point2 start, Point2 end, CornerRule rule);

  bool bounded() const { return bounded_; }
  // The next cell; false when the traversal is over (at once when not bounded).
  bool next(TraversedCell& out);
  // The rest of a kExact traversal started by the constructor, in one loop: the same cells as
  // next() yields, in the same order, without the entry fractions (the mapper's and the
  // closure maps' rays: two thirds of a building log's time went to next()). `visit` takes a
  // CellIndex and returns bool (false stops).
  template <class Visitor>
  TraversalEnd run_exact(Visitor&& visit);

 private:
  void refill();  // computes the cells of the next grid-line crossing into pending_
  void push(int x, int y, double fraction);

  CornerRule rule_;
  bool bounded_ = false;
  bool started_ = false;
  bool done_ = false;
  int x_ = 0, y_ = 0;             // current cell
  CellIndex end_;                 // the cell containing the end point
  int sx_ = 0, sy_ = 0;           // step directions (-1, 0, +1)
  double adx_ = 0.0, ady_ = 0.0;  // |end - start| in cell units
  double nx_ = 0.0, ny_ = 0.0;    // distance from start, along each axis, to the next grid line
  bool on_row_line_ = false;      // supercover: the segment lies along a horizontal grid line
  bool on_col_line_ = false;      // ... along a vertical grid line
  TraversedCell pending_[4];
  int pending_count_ = 0;
  int pending_head_ = 0;
};

template <class Visitor>
TraversalEnd SegmentTraversal::run_exact(Visitor&& visit) {
  if (!bounded_) return TraversalEnd::kUnbounded;
  // The state of refill()'s kExact branches, held in locals.
  int x = x_, y = y_;
  double nx = nx_, ny = ny_;
  if (!visit(CellIndex{x, y})) return TraversalEnd::kStopped;
  for (;;) {
    const bool cross_x = sx_ != 0 && x != end_.x && nx < adx_;
    const bool cross_y = sy_ != 0 && y != end_.y && ny < ady_;
    if (cross_x || cross_y) {
      bool step_x = cross_x;
      bool step_y = cross_y;
      if (cross_x && cross_y) {
        const double tx = nx * ady_;
        const double ty = ny * adx_;
        step_x = tx <= ty;
        step_y = ty <= tx;
      }
      if (step_x && step_y) {  // exactly through a corner: x first
        x += sx_;
        if (!visit(CellIndex{x, y})) return TraversalEnd::kStopped;
        y += sy_;
        nx += 1.0;
        ny += 1.0;
      } else if (step_x) {
        x += sx_;
        nx += 1.0;
      } else {
        y += sy_;
        ny += 1.0;
      }
      if (!visit(CellIndex{x, y})) return TraversalEnd::kStopped;
      continue;
    }
    if (x == end_.x && y == end_.y) return TraversalEnd::kComplete;
    if (x != end_.x) {
      x += end_.x > x ? 1 : -1;
    } else {
      y += end_.y > y ? 1 : -1;
    }
    if (!visit(CellIndex{x, y})) return TraversalEnd::kStopped;
  }
}

// Calls visit for each cell of the segment (see above). The visitor takes (CellIndex) or
// (CellIndex, double entry_fraction) and returns void, or bool (false stops the traversal).
template <class Visitor>
TraversalEnd traverse_segment(const GridFrame& frame, Point2 start, Point2 end, CornerRule rule, Visitor&& visit) {
  SegmentTraversal traversal(frame, start, end, rule);
  if (!traversal.bounded()) return TraversalEnd::kUnbounded;
  constexpr bool kWantsFraction = std::is_invocable_v<Visitor&, CellIndex, double>;
  if constexpr (!kWantsFraction) {
    if (rule == CornerRule::kExact) {
      return traversal.run_exact([&visit](CellIndex c) {
        if constexpr (std::is_void_v<std::invoke_result_t<Visitor&, CellIndex>>) {
          visit(c);
          return true;
        } else {
          return static_cast<bool>(visit(c));
        }
      });
    }
  }
  TraversedCell c;
  while (traversal.next(c)) {
    if constexpr (kWantsFraction) {
      if constexpr (std::is_void_v<std::invoke_result_t<Visitor&, CellIndex, double>>) {
        visit(c.cell, c.entry_fraction);
      } else if (!visit(c.cell, c.entry_fraction)) {
        return TraversalEnd::kStopped;
      }
    } else {
      if constexpr (std::is_void_v<std::invoke_result_t<Visitor&, CellIndex>>) {
        visit(c.cell);
      } else if (!visit(c.cell)) {
        return TraversalEnd::kStopped;
      }
    }
  }
  return TraversalEnd::kComplete;
}

// The cells of traverse_segment, as a list (empty when unbounded).
std::vector<CellIndex> cells_on_segment(const GridFrame& frame, Point2 start, Point2 end, CornerRule rule);

}  // namespace botlab
