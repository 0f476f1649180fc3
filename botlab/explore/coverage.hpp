#pragma once
// How much of a true world an exploration has mapped.
//
// Reachable free space of the true world: the free cells (log-odds < 0) whose centres are more
// than robot_radius_m from the centre of every occupied (> 0) cell (the exact rule of
// planning::DistanceGrid::is_clear, with only occupied cells as obstacles), 4-connected to the
// start's cell. Unknown cells of the true world are not part of it (the BotLab maps are SLAM maps
// whose outside is unknown).
//
// Explored: a reachable cell whose centre lies in a known (log-odds != 0) cell of the explored
// map (any placement; the explored map is in the world frame, as SLAM started at the true start
// pose).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::explore {

struct ReachableSpace {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> mask;  // row-major over the world grid, 1 = reachable
  std::size_t cells = 0;
};

// Throws std::invalid_argument for a negative or non-finite radius. A start outside the grid,
// on a cell that is not free or not clear, gives an empty space.
ReachableSpace reachable_free_space(const OccupancyGrid& world, Point2 start, double robot_radius_m);

struct Coverage {
  std::size_t reachable_cells = 0;
  std::size_t explored_cells = 0;
  double fraction() const {
    return reachable_cells ? static_cast<double>(explored_cells) / static_cast<double>(reachable_cells) : 0.0;
  }
};

Coverage explored_coverage(const ReachableSpace& reachable, const OccupancyGrid& world,
                           const OccupancyGrid& explored_map);

std::size_t count_free_cells(const OccupancyGrid& grid);

// Lower bounds on the path any exploration of the reachable space must drive, starting and ending
// at `start`, with a sensor of range sensor_range_m that sees along straight lines through free
// space. To see cell c the robot must stand at some p with |p - c| <= r in sight of c, so it
// drives at least 2 g(start, p) >= 2 (g(start, c) - r) for the free-space shortest path g, for the
// farthest c. Both bounds are valid and loose (one cell, the farthest, of all that must be seen):
//   straight_m: g taken as the straight line;
//   geodesic_m: g from an 8-connected Dijkstra over the free cells (corners cut: optimistic),
//     divided by 1/cos(22.5 deg) = 1.0824 (the most an 8-connected path exceeds the straight line
//     it follows) less 4 cells for the cell centres, so it stays below the continuous path.
struct CoverageLowerBounds {
  double straight_m = 0.0;
  double geodesic_m = 0.0;
  double farthest_straight_m = 0.0;  // max |c - start| over the reachable cells
  double farthest_geodesic_m = 0.0;  // max g(start, c) as bounded above
};
CoverageLowerBounds coverage_lower_bounds(const ReachableSpace& reachable, const OccupancyGrid& world, Point2 start,
                                          double sensor_range_m);

}  // namespace botlab::explore
