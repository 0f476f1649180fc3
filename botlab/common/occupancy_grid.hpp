#pragma once
// Occupancy grid with BotLab semantics: each cell holds int8 log-odds of being occupied,
// > 0 occupied, < 0 free, 0 unknown. Cell (x, y) covers the square whose lower-left corner is
// origin + (x, y) * meters_per_cell; cells are stored row-major, index y * width + x.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab {

using CellOdds = int8_t;

struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

enum class CellState { kFree, kUnknown, kOccupied };

// Where a grid's cells are in the world: the one placement rule of the project (the occupancy
// grid, the planner's distance grid, the grid traversal and the SLAM likelihood field use it).
// Cell (x, y) covers the half-open square origin + [x, x+1) x [y, y+1) cells, so the cell of a
// point is floor division: a point exactly on a border between cells belongs to the cell above
// or to the right of it, and negative coordinates round down (-0.5 cells is cell -1).
// A point with a coordinate 2^30 cells or more from the origin (or infinite, or NaN) has no
// cell: world_to_cell saturates that coordinate to +-kFarCell (NaN to -kFarCell), a cell no grid
// contains and whose neighbours do not overflow an int, and cell_containing says false.
struct GridFrame {
  static constexpr int kFarCell = 1 << 30;

  Point2 origin;                  // world position of cell (0, 0)'s lower-left corner [m]
  double meters_per_cell = 0.05;  // [m]

  CellIndex world_to_cell(Point2 world) const;
  // The cell containing a world point into `cell`; false (and `cell` untouched) when the point
  // has no cell (see above).
  bool cell_containing(Point2 world, CellIndex& cell) const;
  // World position of a cell's centre [m].
  Point2 cell_center(CellIndex c) const {
    return {origin.x + (c.x + 0.5) * meters_per_cell, origin.y + (c.y + 0.5) * meters_per_cell};
  }
  bool operator==(const GridFrame& o) const {
    return origin.x == o.origin.x && origin.y == o.origin.y && meters_per_cell == o.meters_per_cell;
  }
  bool operator!=(const GridFrame& o) const { return !(*this == o); }
};

// How a grid grew: old cell (x, y) is new cell (x + shift_x, y + shift_y).
struct GridGrowth {
  int shift_x = 0;
  int shift_y = 0;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // A grid of width x height unknown (0) cells. Throws std::invalid_argument for negative
  // sizes, a non-positive or non-finite cell size or a non-finite origin.
  OccupancyGrid(int width, int height, double meters_per_cell, Point2 origin = {});

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t num_cells() const { return cells_.size(); }
  double meters_per_cell() const { return meters_per_cell_; }
  Point2 origin() const { return origin_; }  // world position of cell (0, 0)'s lower-left corner
  GridFrame frame() const { return {origin_, meters_per_cell_}; }

  bool contains(CellIndex c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }

  // Log-odds of a cell; cells outside the grid read as unknown (0), as in BotLab.
  CellOdds log_odds(CellIndex c) const { return contains(c) ? cells_[index(c)] : CellOdds{0}; }
  // Writes a cell; writes outside the grid are ignored and return false.
  bool set_log_odds(CellIndex c, CellOdds value);
  CellState state(CellIndex c) const;

  // The cell containing a world point, by GridFrame's rule (may lie outside the grid).
  CellIndex world_to_cell(Point2 world) const { return frame().world_to_cell(world); }
  // World position of a cell's centre.
  Point2 cell_center(CellIndex c) const { return frame().cell_center(c); }

  // Grows the grid where needed so that it covers the world box [lo, hi] grown by margin_m on
  // every side; new cells are unknown and the origin moves by whole cells, so every old cell
  // keeps its place in the world. A side grows to at most max_cells_per_side cells (the box may
  // then stay partly outside: check contains()). Returns the growth, or nullopt when the grid
  // already covered the box (or could not grow). Non-finite corners are ignored.
  std::optional<GridGrowth> grow_to_contain(Point2 lo, Point2 hi, double margin_m, int max_cells_per_side);

  const std::vector<CellOdds>& cells() const { return cells_; }
  std::vector<CellOdds>& mutable_cells() { return cells_; }

  bool operator==(const OccupancyGrid& o) const;
  bool operator!=(const OccupancyGrid& o) const { return !(*this == o); }

 private:
  std::size_t index(CellIndex c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x);
  }

  int width_ = 0;
  int height_ = 0;
  double meters_per_cell_ = 0.05;
  Point2 origin_;
  std::vector<CellOdds> cells_;
};

}  // namespace botlab
