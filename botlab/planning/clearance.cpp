#include "botlab/planning/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "botlab/planning/grid_segment.hpp"

namespace botlab::planning {
namespace {

// A window of cells around `c` reaching `reach` cells each way, clipped to [0, w) x [0, h).
// 64-bit so saturated far cells cannot overflow.
struct Window {
  int64_t x0, x1, y0, y1;
};
Window window_around(CellIndex c, int64_t reach, int w, int h) {
  return {std::max<int64_t>(0, int64_t{c.x} - reach), std::min<int64_t>(w - 1, int64_t{c.x} + reach),
          std::max<int64_t>(0, int64_t{c.y} - reach), std::min<int64_t>(h - 1, int64_t{c.y} + reach)};
}

}  // namespace

bool point_is_clear(const DistanceGrid& grid, Point2 p, double radius_m) {
  const int64_t blocked = max_blocked_squared_cells(radius_m, grid.meters_per_cell());
  const CellIndex c = grid.world_to_cell(p);
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !grid.contains(c)) return false;
  const int64_t sq = grid.squared_cells(c);
  if (sq == kNoObstacleSquaredCells) return true;
  const double radius_cells = radius_m / grid.meters_per_cell();
  const double limit = radius_cells * radius_cells * (1.0 + 2e-9);  // blocked when d^2 <= limit
  // The point is within half a cell diagonal of its cell's centre, so the nearest obstacle is at
  // least sqrt(sq) - sqrt(1/2) cells away: far-away cells need no search.
  const double lower = std::sqrt(static_cast<double>(sq)) - std::sqrt(0.5);
  if (sq > blocked && lower > 0.0 && lower * lower > limit) return true;
  const double px = (p.x - grid.origin().x) / grid.meters_per_cell();
  const double py = (p.y - grid.origin().y) / grid.meters_per_cell();
  const auto reach = static_cast<int64_t>(std::ceil(radius_cells)) + 1;
  const Window win = window_around(c, reach, grid.width(), grid.height());
  for (int64_t y = win.y0; y <= win.y1; ++y) {
    for (int64_t x = win.x0; x <= win.x1; ++x) {
      const CellIndex n{static_cast<int>(x), static_cast<int>(y)};
      if (!grid.is_obstacle(n)) continue;
      const double dx = static_cast<double>(x) + 0.5 - px;
      const double dy = static_cast<double>(y) + 0.5 - py;
      if (dx * dx + dy * dy <= limit) return false;
    }
  }
  return true;
}

Clearance::Clearance(const DistanceGrid& grid, double radius_m)
    : grid_(&grid),
      radius_m_(radius_m),
      blocked_sq_(planning::max_blocked_squared_cells(radius_m, grid.meters_per_cell())) {}

Clearance Clearance::for_endpoints(const DistanceGrid& grid, double radius_m, Point2 start, Point2 goal) {
  Clearance rule(grid, radius_m);
  for (const Point2 p : {start, goal}) {
    const CellIndex c = grid.world_to_cell(p);
    if (grid.contains(c) && !rule.is_passable(c) && point_is_clear(grid, p, radius_m)) {
      rule.exempt(c);
    }
  }
  return rule;
}

void Clearance::exempt(CellIndex c) {
  if (is_exempt(c)) return;
  if (num_exempt_ == 2) throw std::logic_error("Clearance: at most 2 exempt cells");
  exempt_[num_exempt_++] = c;
}

bool Clearance::is_exempt(CellIndex c) const {
  for (int i = 0; i < num_exempt_; ++i) {
    if (exempt_[i] == c) return true;
  }
  return false;
}

bool Clearance::is_passable(CellIndex c) const {
  if (!grid_->contains(c)) return false;
  return grid_->squared_cells(c) > blocked_sq_ || is_exempt(c);
}

bool Clearance::segment_is_clear(Point2 a, Point2 b) const {
  return for_each_segment_cell(grid_->geometry(), a, b, [this](CellIndex c) { return is_passable(c); });
}

bool Clearance::path_is_clear(const std::vector<Point2>& path) const {
  if (path.empty()) return false;
  if (path.size() == 1) return segment_is_clear(path[0], path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!segment_is_clear(path[i - 1], path[i])) return false;
  }
  return true;
}

bool waypoint_is_safe_botlab(const OccupancyGrid& map, Point2 waypoint, double radius_m) {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw std::invalid_argument("robot radius must be finite and >= 0");
  }
  const CellIndex c = map.frame().world_to_cell(waypoint);
  const double radius_cells = radius_m / map.meters_per_cell();
  // Unsafe when an occupied centre is strictly closer than the radius (tolerance 1e-9).
  const double limit = radius_cells * radius_cells * (1.0 - 2e-9);
  const auto reach = static_cast<int64_t>(std::ceil(radius_cells));
  const Window win = window_around(c, reach, map.width(), map.height());
  for (int64_t y = win.y0; y <= win.y1; ++y) {
    for (int64_t x = win.x0; x <= win.x1; ++x) {
      const int64_t dx = x - c.x;
      const int64_t dy = y - c.y;
      const int64_t d2 = dx * dx + dy * dy;
      if (d2 != 0 && static_cast<double>(d2) >= limit) continue;
      if (map.log_odds({static_cast<int>(x), static_cast<int>(y)}) > 0) return false;
    }
  }
  return true;
}

}  // namespace botlab::planning
