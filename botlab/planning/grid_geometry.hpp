#pragma once
// Where a grid's cells are in the world: cell (x, y) covers the square whose lower-left corner
// is origin + (x, y) * meters_per_cell (the OccupancyGrid convention).
#include <cmath>
#include <limits>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::planning {

struct GridGeometry {
  Point2 origin;                  // world position of cell (0, 0)'s lower-left corner [m]
  double meters_per_cell = 0.05;  // [m]

  // The cell containing a world point, by floor division as OccupancyGrid::world_to_cell does,
  // except that points more than 1e9 cells away or non-finite saturate to a far cell (NaN to
  // INT_MIN) instead of overflowing.
  CellIndex world_to_cell(Point2 world) const {
    return {floor_to_cell((world.x - origin.x) / meters_per_cell),
            floor_to_cell((world.y - origin.y) / meters_per_cell)};
  }
  // World position of a cell's centre [m].
  Point2 cell_center(CellIndex c) const {
    return {origin.x + (c.x + 0.5) * meters_per_cell, origin.y + (c.y + 0.5) * meters_per_cell};
  }

  // floor(v) as an int, saturated at +-1e9 (NaN gives INT_MIN).
  static int floor_to_cell(double v) {
    constexpr double kLimit = 1.0e9;
    if (!(v > -kLimit)) return std::numeric_limits<int>::min();
    if (v >= kLimit) return std::numeric_limits<int>::max();
    return static_cast<int>(std::floor(v));
  }
};

inline GridGeometry geometry_of(const OccupancyGrid& map) { return {map.origin(), map.meters_per_cell()}; }

}  // namespace botlab::planning
