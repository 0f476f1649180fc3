#pragma once
// The simulated world: which cells of a BotLab occupancy grid are walls. A cell is a wall when
// its log-odds is > 0 (BotLab's "occupied"); free (< 0) and unknown (0) cells, and everything
// outside the grid, are open space. Cell (x, y) is the square [origin + (x, y) * m,
// origin + (x + 1, y + 1) * m), m = meters_per_cell, as in botlab::OccupancyGrid.
#include <cstdint>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::sim {

class World {
 public:
  explicit World(const OccupancyGrid& grid);
  // Reads a BotLab .map; throws botlab::InputError (naming file and line) on a bad file.
  static World from_map_file(const std::string& path);

  int width() const { return width_; }    // [cells]
  int height() const { return height_; }  // [cells]
  double meters_per_cell() const { return meters_per_cell_; }
  Point2 origin() const { return origin_; }  // lower-left corner of cell (0, 0) [m]
  Point2 max_corner() const;                 // upper-right corner of the grid [m]

  bool in_grid(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool in_grid(Point2 p) const;
  // Wall test; cells outside the grid are never walls.
  bool is_wall(int x, int y) const {
    return in_grid(x, y) &&
           walls_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)] != 0;
  }
  // The cell containing a point (floor division; may lie outside the grid).
  CellIndex cell_at(Point2 p) const;
  Point2 cell_center(CellIndex c) const;
  std::size_t wall_count() const { return wall_count_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double meters_per_cell_ = 0.05;
  Point2 origin_;
  std::vector<uint8_t> walls_;  // row-major, 1 = wall
  std::size_t wall_count_ = 0;
};

}  // namespace botlab::sim
