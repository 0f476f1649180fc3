#pragma once
// Frontiers of an occupancy grid, after B. Yamauchi, "A Frontier-Based Approach for Autonomous
// Exploration", IEEE CIRA 1997: a frontier cell is a free cell (log-odds < 0) with at least one
// unknown (log-odds 0) 4-neighbour; frontier cells are grouped into frontiers by 8-connectivity
// (BotLab's rule), and frontiers shorter than a minimum length are dropped as noise.
//
// Cells outside the grid are not unknown: nothing beyond the map's edge can be explored, so a
// free cell on the edge is not a frontier cell for that reason alone.
//
// Unknown holes (fill_unknown_holes): a small 4-connected region of unknown cells is a gap
// between lidar rays (at 3 m, 300 rays per turn are 6 cm apart, more than a 5 cm cell), not
// unexplored space. A single-cell hole would make 4 frontier cells, a 0.2 m "frontier" in the
// middle of mapped floor, and, unknown counting as an obstacle for the planner, would close a
// corridor. The explorer fills such holes as free before it looks for frontiers or plans.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::explore {

struct FrontierOptions {
  // A frontier is kept when its length, cells x meters_per_cell (BotLab's measure), is at least
  // this [m]. BotLab's course code used 0.1-0.35 m.
  double min_length_m = 0.2;

  void check() const;  // throws std::invalid_argument naming the bad field
};

struct Frontier {
  std::vector<CellIndex> cells;  // in row-major order of the grid
  Point2 centroid;               // mean of the cell centres [m] (may lie off the frontier)
  double length_m = 0.0;         // cells.size() * meters_per_cell
};

// Sets every unknown cell of each 4-connected unknown region of at most max_hole_cells cells to
// `fill` (a free log-odds, default -1); returns the number of cells set. max_hole_cells <= 0
// changes nothing. Throws std::invalid_argument unless fill < 0.
std::size_t fill_unknown_holes(OccupancyGrid& map, int max_hole_cells, CellOdds fill = -1);

// True when `c` is a frontier cell: free, with an unknown 4-neighbour inside the grid.
bool is_frontier_cell(const OccupancyGrid& map, CellIndex c);

// A group of frontier cells (8-connected, any order) as a Frontier: cells sorted row-major, its
// length and centroid; nullopt when shorter than options.min_length_m. find_frontiers and the
// incremental FrontierTracker (map_updates.hpp) both end here.
std::optional<Frontier> make_frontier(const OccupancyGrid& map, std::vector<CellIndex> cells,
                                      const FrontierOptions& options);

// The frontiers of `map`, in the row-major order of their first cell (deterministic). Throws
// std::invalid_argument for bad options.
std::vector<Frontier> find_frontiers(const OccupancyGrid& map, const FrontierOptions& options = {});

}  // namespace botlab::explore
