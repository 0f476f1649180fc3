#pragma once
// Obstacle distance grid: for every cell of an occupancy grid, the exact Euclidean distance from
// its centre to the centre of the nearest obstacle cell, 0 on obstacles (BotLab's
// ObstacleDistanceGrid, computed exactly instead of by a bounded search).
//
// Method: the separable squared Euclidean distance transform of P. F. Felzenszwalb and
// D. P. Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing 8 (2012):
// a pass down each column finds the squared distance to the nearest obstacle in that column,
// then a pass along each row takes the lower envelope of the parabolas (x - q)^2 + column(q).
// All arithmetic is on integers (the envelope's breakpoints are compared as fractions), so squared
// distances (in cells^2) are exact; the metre values are sqrt(squared cells) * meters_per_cell
// rounded to float. O(width * height); a 300 x 300 map takes well under a millisecond.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"

namespace botlab::planning {

struct DistanceGridOptions {
  // A cell is an obstacle when its log-odds >= obstacle_min_log_odds. The default 0 is BotLab's
  // rule: occupied (> 0) and unknown (0) cells are obstacles, only free (< 0) cells are not.
  // 1 treats unknown cells as free (e.g. to plan into unexplored space); must be in [-127, 128]
  // (-127 makes everything but -128 an obstacle, 128 makes nothing an obstacle).
  int obstacle_min_log_odds = 0;

  void check() const;  // throws std::invalid_argument naming the field (outside [-127, 128])
};

// Squared distance [cells^2] stored for cells with no obstacle anywhere in the grid.
constexpr int64_t kNoObstacleSquaredCells = INT64_MAX;

// The largest squared cell distance [cells^2] that is within radius_m of an obstacle: a cell is
// clear for a robot of radius radius_m exactly when its squared distance exceeds this, i.e. when
// its distance is MORE than the radius. Ties are blocked: a 3-cell gap between walls (centre
// cell exactly 2 cells = 0.10 m from both) does not let a 0.10 m robot through, which the
// BotLab problems require (astar-w20/narrow query 3, astar/narrow query 3). The comparison
// sqrt(k) * meters_per_cell <= radius_m uses a relative tolerance of 1e-9 so decimal inputs land
// on the intended side (0.1 m at 0.05 m/cell is exactly 2 cells). Throws std::invalid_argument
// for a negative or non-finite radius or a non-positive cell size.
int64_t max_blocked_squared_cells(double radius_m, double meters_per_cell);

// A box of cells [x0, x1] x [y0, y1], bounds included.
struct CellBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
};

// What an incremental update did (DistanceGrid::update(map, changed)).
struct DistanceUpdateStats {
  std::size_t changed_cells = 0;   // cells the caller said may have changed
  std::size_t flipped_cells = 0;   // of those, cells whose obstacle state flipped
  std::size_t affected_cells = 0;  // cells whose distance was recomputed
  std::size_t window_cells = 0;    // cells transformed (all windows; the map's size when full)
  int passes = 0;                  // windows transformed (a window too small is grown)
  bool full = false;               // fell back to the whole map
};

class DistanceGrid {
 public:
  DistanceGrid() = default;
  // Builds the grid for `map` (cells outside the map are not obstacles: the map edge does not
  // block, as in BotLab; A* never leaves the map anyway). Throws std::invalid_argument for an
  // obstacle_min_log_odds outside [-127, 128] or a map wider or taller than 2^20 cells.
  explicit DistanceGrid(const OccupancyGrid& map, const DistanceGridOptions& options = {});

  // Recomputes in place for a new map (reuses the buffers; the map may change size).
  void update(const OccupancyGrid& map);

  // Brings the grid up to date for `map` when only the cells `changed` (row-major indices; any
  // superset of the cells that differ from the map of the last update) may differ, at a cost
  // that depends on the changes, not on the map's size. The result equals update(map), cell for
  // cell (unit test: random edits). Falls back to update(map) when the map's geometry changed,
  // when the old map had no obstacle, or when more than half the map is affected.
  //
  // Method: the dynamic update of an obstacle distance map (B. Lau, C. Sprunk and W. Burgard,
  // "Improved updating of Euclidean distance maps and Voronoi diagrams", IROS 2010) limits the
  // work to the cells whose nearest obstacle changes; here those cells are found and recomputed
  // exactly. A cell p can change only if some flipped cell c lies within its old distance:
  // |p - c| <= d_old(p) (an added obstacle nearer than the old nearest, or a removed one that was
  // the nearest). That set is star-shaped about c (every point q between p and c has
  // d_old(q) >= d_old(p) - |p - q| >= |q - c|), so an 8-connected flood from each flip over the
  // cells with |p - c| <= d_old(p) + sqrt(2) (cell centres lie within half a diagonal of the
  // segment) reaches all of them. They are recomputed with the exact separable transform on
  // their bounding box grown by a margin; a cell's window distance is exact when it is no more
  // than the distance to the window's outside (no obstacle out there can be nearer); otherwise
  // the margin doubles, up to the whole map.
  DistanceUpdateStats update(const OccupancyGrid& map, const std::vector<std::size_t>& changed);

  int width() const { return width_; }
  int height() const { return height_; }
  double meters_per_cell() const { return geometry_.meters_per_cell; }
  Point2 origin() const { return geometry_.origin; }
  const GridFrame& geometry() const { return geometry_; }
  bool contains(CellIndex c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  CellIndex world_to_cell(Point2 world) const { return geometry_.world_to_cell(world); }
  Point2 cell_center(CellIndex c) const { return geometry_.cell_center(c); }
  const DistanceGridOptions& options() const { return options_; }

  // Distance [m] from the cell's centre to the nearest obstacle cell's centre; 0 on obstacles,
  // +infinity when the map has no obstacle. Precondition: contains(c).
  float distance_m(CellIndex c) const { return distance_m_[index(c)]; }
  // The same distance exactly, in squared cells (kNoObstacleSquaredCells when there is none).
  int64_t squared_cells(CellIndex c) const { return squared_cells_[index(c)]; }
  bool is_obstacle(CellIndex c) const { return squared_cells_[index(c)] == 0; }
  // True when the cell is in the map and its distance exceeds radius_m (the exact rule of
  // max_blocked_squared_cells). Cells outside the map are not clear.
  bool is_clear(CellIndex c, double radius_m) const;

  // Row-major (index y * width + x), like OccupancyGrid::cells().
  const std::vector<float>& distances_m() const { return distance_m_; }
  const std::vector<int64_t>& all_squared_cells() const { return squared_cells_; }

  std::size_t index(CellIndex c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x);
  }

 private:
  DistanceGridOptions options_;
  int width_ = 0;
  int height_ = 0;
  GridFrame geometry_;
  std::vector<int64_t> squared_cells_;
  std::vector<float> distance_m_;
  // Scratch: column distances [cells], and for the row pass the parabola vertices and the
  // envelope boundaries as fractions.
  std::vector<int32_t> column_;
  std::vector<int> envelope_vertex_;
  std::vector<int64_t> envelope_num_;
  std::vector<int64_t> envelope_den_;
  std::vector<int64_t> row_input_;
  // Scratch of the incremental update.
  std::vector<std::size_t> flips_;
  std::vector<std::size_t> affected_;
  std::vector<std::size_t> stack_;
  std::vector<uint32_t> affected_mark_;  // == epoch_: in affected_ this update
  std::vector<uint32_t> visit_mark_;     // == visit_id_: visited by the current flip's flood
  uint32_t epoch_ = 0;
  uint32_t visit_id_ = 0;
  std::vector<int64_t> window_sq_;
  std::vector<float> window_m_;

  // The exact transform of the window [x0, x0 + ww) x [y0, y0 + wh) of `map`, counting only the
  // obstacles inside it, written row-major (ww per row) to out_sq and out_m.
  void transform_window(const OccupancyGrid& map, int x0, int y0, int ww, int wh, int64_t* out_sq, float* out_m);

  // The steps of update(map, changed).
  // Into flips_: the cells of `changed` whose obstacle state differs from the stored grid's.
  void find_flipped_cells(const OccupancyGrid& map, const std::vector<std::size_t>& changed);
  // Into affected_: the cells whose distance can change, found by a flood from each flip;
  // `max_old_cells` grows to their largest old distance [cells]. False when the whole map must
  // be recomputed (the old map had no obstacle, or more than half the map is affected).
  bool find_affected_cells(double& max_old_cells);
  bool flood_from_flip(std::size_t flip, double& max_old_cells);
  // Transforms the affected cells' box grown by a margin, doubling the margin until the window
  // is exact for every affected cell, and stores their distances.
  void recompute_affected_cells(const OccupancyGrid& map, double max_old_cells, DistanceUpdateStats& stats);
  // True when window_sq_ (the transform of `window`) holds every affected cell's true distance:
  // none is farther from its window obstacle than from the window's outside.
  bool window_is_exact(const CellBox& window) const;
  void copy_window_to_affected_cells(const CellBox& window);
};

}  // namespace botlab::planning
