#pragma once
// Building occupancy grids from rectangles, for the project's worlds (data/worlds) and for tests
// that need a world of known geometry. A rectangle covers exactly the cells whose centres lie
// inside it, so rectangles whose edges lie on cell boundaries fill whole cells and the walls'
// faces are at known coordinates.
#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::sim {

inline constexpr CellOdds kWallOdds = 127;   // BotLab's largest log-odds: surely occupied
inline constexpr CellOdds kFreeOdds = -127;  // surely free

class GridBuilder {
 public:
  // A grid of width_m x height_m (rounded to whole cells) with its lower-left corner at
  // `origin`, every cell set to `fill`.
  GridBuilder(double width_m, double height_m, double meters_per_cell, Point2 origin, CellOdds fill);

  // Sets the cells whose centres lie in [lo, hi) (world coordinates [m]).
  GridBuilder& fill_rect(Point2 lo, Point2 hi, CellOdds value);
  // A closed room: `inner_lo`..`inner_hi` free, surrounded by walls `thickness_m` thick.
  GridBuilder& room(Point2 inner_lo, Point2 inner_hi, double thickness_m);

  const OccupancyGrid& grid() const { return grid_; }

 private:
  OccupancyGrid grid_;
};

}  // namespace botlab::sim
