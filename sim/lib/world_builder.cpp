#include "sim/lib/world_builder.hpp"

#include <cmath>

namespace botlab::sim {

GridBuilder::GridBuilder(double width_m, double height_m, double meters_per_cell, Point2 origin, CellOdds fill)
    : grid_(static_cast<int>(std::lround(width_m / meters_per_cell)),
            static_cast<int>(std::lround(height_m / meters_per_cell)), meters_per_cell, origin) {
  for (CellOdds& c : grid_.mutable_cells()) c = fill;
}

GridBuilder& GridBuilder::fill_rect(Point2 lo, Point2 hi, CellOdds value) {
  for (int y = 0; y < grid_.height(); ++y) {
    for (int x = 0; x < grid_.width(); ++x) {
      const Point2 c = grid_.cell_center({x, y});
      if (c.x >= lo.x && c.x < hi.x && c.y >= lo.y && c.y < hi.y) grid_.set_log_odds({x, y}, value);
    }
  }
  return *this;
}

GridBuilder& GridBuilder::room(Point2 inner_lo, Point2 inner_hi, double thickness_m) {
  fill_rect({inner_lo.x - thickness_m, inner_lo.y - thickness_m}, {inner_hi.x + thickness_m, inner_hi.y + thickness_m},
            kWallOdds);
  return fill_rect(inner_lo, inner_hi, kFreeOdds);
}

}  // namespace botlab::sim
