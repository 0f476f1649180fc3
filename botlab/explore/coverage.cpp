#include "botlab/explore/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <stdexcept>

#include "botlab/planning/distance_grid.hpp"

namespace botlab::explore {

ReachableSpace reachable_free_space(const OccupancyGrid& world, Point2 start, double robot_radius_m) {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    throw std::invalid_argument("reachable_free_space: robot_radius_m must be finite and >= 0");
  }
  ReachableSpace space;
  space.width = world.width();
  space.height = world.height();
  space.mask.assign(world.num_cells(), 0);
  planning::DistanceGridOptions walls_only;
  walls_only.obstacle_min_log_odds = 1;  // only occupied cells are obstacles
  const planning::DistanceGrid grid(world, walls_only);
  auto open = [&](CellIndex c) {
    return world.contains(c) && world.log_odds(c) < 0 && grid.is_clear(c, robot_radius_m);
  };
  const CellIndex s = world.world_to_cell(start);
  if (!open(s)) return space;
  std::vector<CellIndex> stack{s};
  space.mask[grid.index(s)] = 1;
  constexpr int kDx[4] = {1, -1, 0, 0};
  constexpr int kDy[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const CellIndex c = stack.back();
    stack.pop_back();
    ++space.cells;
    for (int k = 0; k < 4; ++k) {
      const CellIndex n{c.x + kDx[k], c.y + kDy[k]};
      if (!open(n) || space.mask[grid.index(n)]) continue;
      space.mask[grid.index(n)] = 1;
      stack.push_back(n);
    }
  }
  return space;
}

Coverage explored_coverage(const ReachableSpace& reachable, const OccupancyGrid& world,
                           const OccupancyGrid& explored_map) {
  if (reachable.width != world.width() || reachable.height != world.height()) {
    throw std::invalid_argument("explored_coverage: the reachable space is not of this world");
  }
  Coverage coverage;
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(world.width()) + static_cast<std::size_t>(x);
      if (!reachable.mask[i]) continue;
      ++coverage.reachable_cells;
      const CellIndex e = explored_map.world_to_cell(world.cell_center({x, y}));
      if (explored_map.log_odds(e) != 0) ++coverage.explored_cells;
    }
  }
  return coverage;
}

std::size_t count_free_cells(const OccupancyGrid& grid) {
  std::size_t n = 0;
  for (CellOdds v : grid.cells()) n += v < 0 ? 1 : 0;
  return n;
}

CoverageLowerBounds coverage_lower_bounds(const ReachableSpace& reachable, const OccupancyGrid& world, Point2 start,
                                          double sensor_range_m) {
  CoverageLowerBounds b;
  const CellIndex s = world.world_to_cell(start);
  if (!world.contains(s) || reachable.cells == 0) return b;
  const int w = world.width();
  const int h = world.height();
  const double m = world.meters_per_cell();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(world.num_cells(), kInf);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const auto index = [w](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  };
  g[index(s.x, s.y)] = 0.0;
  open.push({0.0, index(s.x, s.y)});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > g[i]) continue;
    const int x = static_cast<int>(i % static_cast<std::size_t>(w));
    const int y = static_cast<int>(i / static_cast<std::size_t>(w));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx;
        const int ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h || world.log_odds({nx, ny}) >= 0) continue;
        const double nd = d + (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * m;
        const std::size_t ni = index(nx, ny);
        if (nd < g[ni]) {
          g[ni] = nd;
          open.push({nd, ni});
        }
      }
    }
  }
  for (int y = 0; y < reachable.height; ++y) {
    for (int x = 0; x < reachable.width; ++x) {
      const std::size_t i = index(x, y);
      if (!reachable.mask[i]) continue;
      const Point2 c = world.cell_center({x, y});
      b.farthest_straight_m = std::max(b.farthest_straight_m, std::hypot(c.x - start.x, c.y - start.y));
      if (std::isfinite(g[i])) {
        b.farthest_geodesic_m = std::max(b.farthest_geodesic_m, std::max(0.0, g[i] / 1.0824 - 4.0 * m));
      }
    }
  }
  b.farthest_geodesic_m = std::max(b.farthest_geodesic_m, b.farthest_straight_m);  // g >= the straight line
  b.straight_m = 2.0 * std::max(0.0, b.farthest_straight_m - sensor_range_m);
  b.geodesic_m = 2.0 * std::max(0.0, b.farthest_geodesic_m - sensor_range_m);
  return b;
}

}  // namespace botlab::explore
