#pragma once
// What "clear" means for a robot of radius r on a DistanceGrid, in one place:
//   - a cell is clear when its centre is more than r from every obstacle cell's centre
//     (DistanceGrid::is_clear, exact integer test, ties blocked);
//   - a point is clear when it is more than r from every obstacle cell's centre (exact point
//     distances, point_is_clear);
//   - a segment is clear when every cell it touches (for_each_segment_cell, the supercover
//     traversal of Amanatides & Woo) is passable: clear, or an exempt endpoint cell.
// Endpoint exemption: a robot can stand where its cell's centre is too close to a wall while the
// robot itself is not (BotLab's astar/convex queries 3 and 5 start on a cell corner whose cell
// centre is exactly 0.10 m from a wall, their points 0.127 m from it, and expect a path). So the
// cell of a start or goal point that is clear itself is passable for that query, even when the
// cell is not. A point that is not clear is never exempted (astar/narrow query 5 starts 0.079 m
// from a wall and expects no path).
//
// Also here: the BotLab astar_test waypoint rule, which the harness checks besides ours.
#include <cstdint>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace botlab::planning {

// True when p is in the map and more than radius_m from the centre of every obstacle cell
// (relative tolerance 1e-9, ties blocked, as max_blocked_squared_cells). Throws
// std::invalid_argument for a bad radius.
bool point_is_clear(const DistanceGrid& grid, Point2 p, double radius_m);

// The clearance rule for one query. Keeps a pointer to `grid`, which must outlive it.
class Clearance {
 public:
  // No exempt cells. Throws std::invalid_argument for a bad radius.
  Clearance(const DistanceGrid& grid, double radius_m);
  // The rule the planner applies to a query: the cell of each endpoint that is not clear but
  // whose point is clear is exempt.
  static Clearance for_endpoints(const DistanceGrid& grid, double radius_m, Point2 start, Point2 goal);

  void exempt(CellIndex c);  // at most 2 cells; more is a programming error (throws logic_error)
  bool is_exempt(CellIndex c) const;
  // In the map and clear, or exempt.
  bool is_passable(CellIndex c) const;
  // Every cell the segment touches is passable.
  bool segment_is_clear(Point2 a, Point2 b) const;
  // Every segment is clear (a one-point path: its cell is passable); an empty path is not.
  bool path_is_clear(const std::vector<Point2>& path) const;

  const DistanceGrid& grid() const { return *grid_; }
  double radius_m() const { return radius_m_; }
  int64_t max_blocked_squared_cells() const { return blocked_sq_; }
  int num_exempt() const { return num_exempt_; }
  CellIndex exempt_cell(int i) const { return exempt_[i]; }

 private:
  const DistanceGrid* grid_;
  double radius_m_;
  int64_t blocked_sq_;
  CellIndex exempt_[2];
  int num_exempt_ = 0;
};

// BotLab's astar_test rule for one waypoint (is_safe_cell): no occupied cell (log-odds > 0)
// has its centre closer than radius_m to the centre of the waypoint's cell. Unknown cells do not
// count. Ties are safe ("at least the radius", as the data README says and BotLab's float
// arithmetic had it); the waypoint's own cell must not be occupied even for radius 0.
bool waypoint_is_safe_botlab(const OccupancyGrid& map, Point2 waypoint, double radius_m);

}  // namespace botlab::planning
