#include "sim/lib/world.hpp"

#include <cmath>

#include "botlab/common/map_file.hpp"

namespace botlab::sim {

World::World(const OccupancyGrid& grid)
    : width_(grid.width()),
      height_(grid.height()),
      meters_per_cell_(grid.meters_per_cell()),
      origin_(grid.origin()),
      walls_(grid.num_cells(), 0) {
  const auto& cells = grid.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] > 0) {
      walls_[i] = 1;
      ++wall_count_;
    }
  }
}

World World::from_map_file(const std::string& path) { return World(read_map_file(path)); }

Point2 World::max_corner() const {
  return {origin_.x + width_ * meters_per_cell_, origin_.y + height_ * meters_per_cell_};
}

bool World::in_grid(Point2 p) const {
  const Point2 hi = max_corner();
  return p.x >= origin_.x && p.y >= origin_.y && p.x < hi.x && p.y < hi.y;
}

CellIndex World::cell_at(Point2 p) const { return GridFrame{origin_, meters_per_cell_}.world_to_cell(p); }

Point2 World::cell_center(CellIndex c) const { return GridFrame{origin_, meters_per_cell_}.cell_center(c); }

}  // namespace botlab::sim
