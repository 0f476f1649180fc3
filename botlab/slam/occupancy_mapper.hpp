#pragma once
// Log-odds occupancy mapping (Probabilistic Robotics 9.2, in BotLab's int8 form).
// Update rule, per scan: every cell the scan touches changes exactly once:
//   - a cell holding the hit of at least one hit ray gains +hit_odds;
//   - otherwise a cell that some ray passes through loses miss_odds
// (hits win over misses in the same scan, so a wall seen edge-on by many rays is not erased by
// the rays that graze it); values are clamped to [-127, 127]. Rays are traversed with
// botlab/common/grid_traversal.hpp (Amanatides & Woo, exact corner rule); a free-space ray
// (scan_projection.hpp) misses every cell up to its end. Cells outside the grid are ignored.
//
// Where a hit ray's hit goes (the endpoint rule). A range ends on an obstacle's surface and the
// obstacle's material lies beyond it; with range noise the endpoint falls in front of the
// surface about half the time. For a surface on a cell boundary (every wall of a grid world, so
// every simulated wall) the plain rule "the endpoint's cell is hit" marks the free cell in front
// of the wall occupied whenever a ray falls short, at +hit_odds against -miss_odds when it does
// not: the walls grow by a cell toward the robot. With a boundary margin, an endpoint closer
// than the margin (measured along the ray) to the far side of its cell is read as a surface on
// that side: the hit goes to the cell containing the point `margin` beyond the endpoint, the
// endpoint's own cell is left unchanged by that ray (it may hold the surface or lie just in
// front of it), and the cells before it are misses. An endpoint deeper in its cell hits that
// cell. Margin 0 is BotLab's rule.
//
// The margin is fixed, or (auto) boundary_margin_noise_factor x the range noise estimated from
// the scans (range_noise.hpp), at most boundary_margin_max_cells of a cell. Measured (README,
// "The endpoint rule"): on a grid world 2.5 sigma leaves a wall face's front cell free (a ray
// falls short of 2.5 sigma once in 160); on the real logs, whose surfaces lie anywhere in
// their cells, any margin moves the hits of surfaces near a cell's far side one cell deeper and
// the maps agree less with the course staff's (made with BotLab's rule), so the default is 0 and
// botlab/slam/world_model.hpp turns the margin on for grid worlds.
#include <cstdint>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/slam/range_noise.hpp"
#include "botlab/slam/scan_projection.hpp"

namespace botlab::slam {

struct OccupancyMapperOptions {
  int hit_odds = 3;   // log-odds added to a hit cell, 1..127 (BotLab's kHitOdds)
  int miss_odds = 1;  // log-odds removed from a passed-through cell, 1..127 (BotLab's kMissOdds)
  // The endpoint rule's margin [m] when not automatic; 0: the endpoint's own cell is always hit
  // (BotLab's rule).
  double boundary_margin_m = 0.0;
  // Automatic margin: boundary_margin_noise_factor x the range noise estimated from the scans so
  // far (0 until there are enough samples), at most boundary_margin_max_cells x the cell size.
  bool auto_boundary_margin = false;
  double boundary_margin_noise_factor = 2.5;
  double boundary_margin_max_cells = 0.5;
  RangeNoiseOptions range_noise;
  // A cell with log-odds >= this is an obstacle to the likelihood field: the boundary between
  // the unknown and the obstacle state of MapUpdateStats::state_flips, 1..127 (SlamCore sets
  // the sensor model's occupied_min_log_odds).
  int obstacle_min_log_odds = 1;

  // Throws std::invalid_argument for odds outside 1..127, a margin outside [0, 1) m, a factor
  // outside [0, 10], a maximum outside [0, 1] cells.
  void check() const;
};

struct MapUpdateStats {
  uint64_t cells_hit = 0;
  uint64_t cells_missed = 0;
  // Cells whose occupied state (log-odds > 0) changed: a likelihood field built on the map
  // needs rebuilding only when this is non-zero.
  uint64_t occupied_flips = 0;
  // Cells whose state changed, each once, in update order; the states: free (log-odds < 0),
  // unknown (0 up to obstacle_min_log_odds - 1), obstacle (>= obstacle_min_log_odds). Both
  // likelihood fields depend on the map only through these states (the cell-centres field on
  // the obstacles, the observed-faces field on obstacles next to free cells), so
  // LikelihoodField::update needs these cells only. A cell first seen free is listed.
  std::vector<CellIndex> state_flips;
  // How many of them changed obstacle state (log-odds >= obstacle_min_log_odds or not).
  uint64_t obstacle_flips = 0;
  uint64_t hits_moved_beyond = 0;  // hit rays whose hit went past their endpoint's cell
  double boundary_margin_m = 0.0;  // the margin this update used
};

class OccupancyMapper {
 public:
  explicit OccupancyMapper(OccupancyMapperOptions options = {});

  // Applies one scan whose rays are in the grid's world frame, in scan order (the range noise
  // estimate uses consecutive rays).
  MapUpdateStats update(OccupancyGrid& grid, const std::vector<ScanRay>& world_rays);

  const OccupancyMapperOptions& options() const { return options_; }
  const RangeNoiseEstimator& range_noise() const { return range_noise_; }
  // The margin an update of a grid of this cell size would use without new samples [m].
  double boundary_margin_m(double meters_per_cell) const;

 private:
  OccupancyMapperOptions options_;
  RangeNoiseEstimator range_noise_;
  // Per cell, the number of the last scan that changed it: "touched in this scan" without
  // clearing a buffer per scan.
  std::vector<uint32_t> last_scan_;
  uint32_t scan_number_ = 0;
};

}  // namespace botlab::slam
