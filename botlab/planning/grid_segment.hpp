#pragma once
// The cells a straight segment touches, for clearance certificates: the common grid traversal
// (botlab/common/grid_traversal.hpp: Amanatides & Woo, crossings ordered by cross products) with
// its conservative corner rule, CornerRule::kSupercover:
//   - the cells containing either endpoint (floor division, GridFrame's rule);
//   - every cell whose interior the segment crosses, in order from a to b;
//   - where the segment passes exactly through a cell corner (including starting there), both
//     cells beside the corner as well as the cell beyond it (so a diagonal step between cell
//     centres visits the two side cells: the "no corner cutting" rule of the planner);
//   - where the segment runs exactly along a grid line, the cells on both sides of it.
#include <utility>

#include "botlab/common/grid_traversal.hpp"
#include "botlab/common/occupancy_grid.hpp"

namespace botlab::planning {

// Calls visit(CellIndex) for the cells the segment a -> b touches (see above), in order along
// the segment; a cell may be visited twice at degenerate crossings. visit returns false to stop
// the traversal early. Returns true when every cell was visited: false when the visitor stopped
// it, or when an endpoint has no cell (GridFrame: non-finite or 2^30 cells away) (nothing is visited then, and
// such a segment is never certified).
template <class Visitor>
bool for_each_segment_cell(const GridFrame& grid, Point2 a, Point2 b, Visitor&& visit) {
  return traverse_segment(grid, a, b, CornerRule::kSupercover, std::forward<Visitor>(visit)) == TraversalEnd::kComplete;
}

}  // namespace botlab::planning
