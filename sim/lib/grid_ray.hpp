#pragma once
// Ray casting against the world's wall cells by exact grid traversal: J. Amanatides and A. Woo,
// "A Fast Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987. The ray visits every
// cell it passes through, in order along the ray, with one comparison and one addition per cell,
// and the range is the exact distance at which the ray crosses into the first wall cell (no
// sampling step, so no wall is missed however thin or however grazing the ray).
//
// It is the one traversal of the project besides botlab/common/grid_traversal.hpp, on purpose:
// a lidar ray only needs the first wall and its distance, and this loop keeps its state in
// registers; the speed it keeps (against casting through the common SegmentTraversal) is in
// sim/README.md, "Tests and benchmark".
#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim {

struct RayHit {
  bool hit = false;      // a wall cell was entered within the maximum range
  double range_m = 0.0;  // distance to the wall's boundary if hit, else the maximum range
  CellIndex cell;        // the wall cell hit (valid if hit)
};

// Casts from `start` along world angle `angle_rad` (counter-clockwise from +x) up to
// `max_range_m`. A start inside a wall cell hits at range 0. Where the ray passes exactly
// through a cell corner it steps in x first. Rays leaving the grid stop as soon as they can no
// longer re-enter it (outside the grid there are no walls).
RayHit cast_ray(const World& world, Point2 start, double angle_rad, double max_range_m);

}  // namespace botlab::sim
