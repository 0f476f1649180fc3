#include "botlab/common/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab {

OccupancyGrid::OccupancyGrid(int width, int height, double meters_per_cell, Point2 origin)
    : width_(width), height_(height), meters_per_cell_(meters_per_cell), origin_(origin) {
  if (width < 0 || height < 0) {
    throw std::invalid_argument("OccupancyGrid: negative size " + std::to_string(width) + " x " +
                                std::to_string(height));
  }
  if (!(meters_per_cell > 0.0) || !std::isfinite(meters_per_cell)) {
    throw std::invalid_argument("OccupancyGrid: meters_per_cell must be positive and finite");
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y)) {
    throw std::invalid_argument("OccupancyGrid: origin must be finite");
  }
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
}

bool OccupancyGrid::set_log_odds(CellIndex c, CellOdds value) {
  if (!contains(c)) return false;
  cells_[index(c)] = value;
  return true;
}

CellState OccupancyGrid::state(CellIndex c) const {
  const CellOdds v = log_odds(c);
  if (v > 0) return CellState::kOccupied;
  if (v < 0) return CellState::kFree;
  return CellState::kUnknown;
}

namespace {

// floor(cells) when it lies strictly within kFarCell of 0; otherwise (and for NaN) false.
bool floor_within(double cells, int& cell) {
  const double f = std::floor(cells);
  if (!(std::abs(f) < GridFrame::kFarCell)) return false;
  cell = static_cast<int>(f);
  return true;
}

// floor(cells) as an int, saturated at +-kFarCell (NaN at -kFarCell).
int saturated_floor(double cells) {
  int cell = 0;
  if (floor_within(cells, cell)) return cell;
  return cells > 0 ? GridFrame::kFarCell : -GridFrame::kFarCell;
}

}  // namespace

CellIndex GridFrame::world_to_cell(Point2 world) const {
  return {saturated_floor((world.x - origin.x) / meters_per_cell),
          saturated_floor((world.y - origin.y) / meters_per_cell)};
}

bool GridFrame::cell_containing(Point2 world, CellIndex& cell) const {
  CellIndex c;
  if (!floor_within((world.x - origin.x) / meters_per_cell, c.x) ||
      !floor_within((world.y - origin.y) / meters_per_cell, c.y)) {
    return false;
  }
  cell = c;
  return true;
}

std::optional<GridGrowth> OccupancyGrid::grow_to_contain(Point2 lo, Point2 hi, double margin_m,
                                                         int max_cells_per_side) {
  if (!std::isfinite(lo.x) || !std::isfinite(lo.y) || !std::isfinite(hi.x) || !std::isfinite(hi.y) ||
      !std::isfinite(margin_m) || width_ == 0 || height_ == 0) {
    return std::nullopt;
  }
  const double m = std::max(margin_m, 0.0);
  const CellIndex need_lo = world_to_cell({std::min(lo.x, hi.x) - m, std::min(lo.y, hi.y) - m});
  const CellIndex need_hi = world_to_cell({std::max(lo.x, hi.x) + m, std::max(lo.y, hi.y) + m});
  if (need_lo.x >= 0 && need_lo.y >= 0 && need_hi.x < width_ && need_hi.y < height_) return std::nullopt;
  // Growth on each side, capped so that the side stays within max_cells_per_side (the low side
  // first: it is where the box left the grid).
  auto grow = [&](int before, int after, int size, int& add_before, int& add_after) {
    add_before = std::max(0, -before);
    add_after = std::max(0, after - (size - 1));
    const long room = std::max<long>(0, static_cast<long>(max_cells_per_side) - size);
    add_before = static_cast<int>(std::min<long>(add_before, room));
    add_after = static_cast<int>(std::min<long>(add_after, room - add_before));
  };
  int left = 0, right = 0, bottom = 0, top = 0;
  grow(need_lo.x, need_hi.x, width_, left, right);
  grow(need_lo.y, need_hi.y, height_, bottom, top);
  if (left + right + bottom + top == 0) return std::nullopt;
  const int new_width = width_ + left + right, new_height = height_ + bottom + top;
  std::vector<CellOdds> grown(static_cast<std::size_t>(new_width) * static_cast<std::size_t>(new_height), 0);
  for (int y = 0; y < height_; ++y) {
    std::copy_n(&cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_)], width_,
                &grown[static_cast<std::size_t>(y + bottom) * static_cast<std::size_t>(new_width) +
                       static_cast<std::size_t>(left)]);
  }
  cells_ = std::move(grown);
  width_ = new_width;
  height_ = new_height;
  origin_ = {origin_.x - left * meters_per_cell_, origin_.y - bottom * meters_per_cell_};
  return GridGrowth{left, bottom};
}

bool OccupancyGrid::operator==(const OccupancyGrid& o) const {
  return width_ == o.width_ && height_ == o.height_ && meters_per_cell_ == o.meters_per_cell_ &&
         origin_.x == o.origin_.x && origin_.y == o.origin_.y && cells_ == o.cells_;
}

}  // namespace botlab
