#pragma once
// The robot footprint, a circle, against the world's wall cells (axis-aligned squares).
//
// Overlap test: broad phase over the wall cells under the footprint's bounding box, narrow phase
// by libccd's Minkowski Portal Refinement intersection test, ccdMPRIntersect (G. Snethen,
// "XenoCollide: Complex Collision Made Simple", Game Programming Gems 7, 2008). libccd works in
// 3D, so both shapes are prisms 2 m tall centred on z = 0. The test is exact up to libccd's
// portal tolerance (1e-10 m); libccd's penetration depths and directions for a curved shape are
// not (they follow the line between the centres, not the shortest way out), so motion is
// resolved with the overlap test alone:
//
// Motion (move) is swept in sub-steps no longer than a quarter of the smaller of the footprint
// radius and the cell size, so no sub-step can jump over a wall cell: no tunnelling at any speed.
// A sub-step whose end overlaps a wall is split into its x and y parts (the larger first), and
// each part is advanced as far as it stays free, to within 1e-6 m of contact by bisection on the
// overlap test; every position kept has been tested free. Walls are faces of grid cells, all
// axis-aligned, so this removes exactly the motion into a wall and keeps the motion along it:
// the footprint slides along a wall it meets at an angle and stops against one it drives
// straight into. Against a convex corner hit off-centre it stops rather than being deflected
// round the corner (a robot pushing into a box corner does not glide round it either).
#include <cstddef>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim {

struct FootprintMove {
  Point2 end;            // where the footprint's centre ends [m]
  bool contact = false;  // some sub-step was blocked by a wall
  Point2 wall_normal;    // unit, out of the wall, of the last blocked part (if contact)
};

class FootprintCollider {
 public:
  // The world must outlive the collider. Throws std::invalid_argument unless radius_m is finite
  // and > 0.
  FootprintCollider(const World& world, double radius_m);

  // True when the footprint centred at `center` overlaps a wall cell; *cell (may be null)
  // receives one such cell.
  bool overlaps(Point2 center, CellIndex* cell = nullptr) const;
  // True when the footprint centred at `center` comes within distance_m (>= 0) of a wall cell.
  bool near_wall(Point2 center, double distance_m) const;

  // Moves the footprint's centre from `start` by `displacement` (both [m]) by the rule above.
  // If `start` does not overlap a wall, no position on the way or at the end does either.
  FootprintMove move(Point2 start, Point2 displacement) const;

 private:
  // Centres of the wall cells whose squares meet the box [lo - r, hi + r].
  void walls_near(Point2 lo, Point2 hi, double radius_m, std::vector<Point2>& out) const;
  bool circle_overlaps(Point2 center, double radius_m, const std::vector<Point2>& walls, std::size_t* hit) const;
  // The farthest free point on the segment from `from` (free) by `delta`; `walls` must hold
  // every wall cell the footprint can meet on the segment.
  Point2 advance(Point2 from, Point2 delta, const std::vector<Point2>& walls, bool* blocked) const;

  const World& world_;
  double radius_m_;
  double max_substep_m_;  // longest sub-step of move() [m]
};

}  // namespace botlab::sim
