#include "botlab/explore/frontiers.hpp"

#include "botlab/explore/grid_neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace botlab::explore {
namespace {

std::size_t index_of(const OccupancyGrid& map, int x, int y) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width()) + static_cast<std::size_t>(x);
}

}  // namespace

std::size_t fill_unknown_holes(OccupancyGrid& map, int max_hole_cells, CellOdds fill) {
  if (fill >= 0) throw std::invalid_argument("fill_unknown_holes: fill must be a free (< 0) value");
  if (max_hole_cells <= 0) return 0;
  std::vector<CellOdds>& cells = map.mutable_cells();
  // Flood fill each unknown region once; `visited` marks cells already assigned to a region.
  std::vector<uint8_t> visited(cells.size(), 0);
  std::vector<std::size_t> region;
  std::vector<std::size_t> stack;
  const int w = map.width();
  const int h = map.height();
  std::size_t filled = 0;
  for (std::size_t start = 0; start < cells.size(); ++start) {
    if (cells[start] != 0 || visited[start]) continue;
    region.clear();
    stack.assign(1, start);
    visited[start] = 1;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      region.push_back(i);
      for_each_neighbour4(i, w, h, [&](std::size_t n) {
        if (cells[n] != 0 || visited[n]) return;
        visited[n] = 1;
        stack.push_back(n);
      });
    }
    if (region.size() <= static_cast<std::size_t>(max_hole_cells)) {
      for (std::size_t i : region) cells[i] = fill;
      filled += region.size();
    }
  }
  return filled;
}

void FrontierOptions::check() const {
  if (!std::isfinite(min_length_m) || min_length_m < 0.0) {
    throw std::invalid_argument("FrontierOptions: min_length_m must be finite and >= 0");
  }
}

bool is_frontier_cell(const OccupancyGrid& map, CellIndex c) {
  if (!map.contains(c) || map.log_odds(c) >= 0) return false;
  const std::vector<CellOdds>& cells = map.cells();
  return any_neighbour4(index_of(map, c.x, c.y), map.width(), map.height(),
                        [&](std::size_t n) { return cells[n] == 0; });
}

std::vector<Frontier> find_frontiers(const OccupancyGrid& map, const FrontierOptions& options) {
  options.check();
  const int w = map.width();
  const int h = map.height();
  const std::vector<CellOdds>& cells = map.cells();

  // Frontier cells: free, with an unknown 4-neighbour inside the grid.
  std::vector<uint8_t> frontier(cells.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = index_of(map, x, y);
      if (cells[i] >= 0) continue;
      frontier[i] = any_neighbour4(i, w, h, [&](std::size_t n) { return cells[n] == 0; }) ? 1 : 0;
    }
  }

  // 8-connected groups, found in row-major order of their first cell.
  std::vector<Frontier> result;
  std::vector<CellIndex> stack;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (frontier[index_of(map, x, y)] != 1) continue;
      Frontier f;
      frontier[index_of(map, x, y)] = 2;  // 2: assigned to a group
      stack.assign(1, CellIndex{x, y});
      while (!stack.empty()) {
        const CellIndex c = stack.back();
        stack.pop_back();
        f.cells.push_back(c);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = c.x + dx;
            const int ny = c.y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            uint8_t& mark = frontier[index_of(map, nx, ny)];
            if (mark != 1) continue;
            mark = 2;
            stack.push_back({nx, ny});
          }
        }
      }
      if (std::optional<Frontier> kept = make_frontier(map, std::move(f.cells), options))
        result.push_back(std::move(*kept));
    }
  }
  return result;
}

std::optional<Frontier> make_frontier(const OccupancyGrid& map, std::vector<CellIndex> cells,
                                      const FrontierOptions& options) {
  Frontier f;
  f.cells = std::move(cells);
  f.length_m = static_cast<double>(f.cells.size()) * map.meters_per_cell();
  // A tolerance of a millionth of a cell, so 4 cells of 0.05 m make a 0.2 m frontier.
  if (f.cells.empty() || f.length_m + 1e-6 * map.meters_per_cell() < options.min_length_m) return std::nullopt;
  std::sort(f.cells.begin(), f.cells.end(),
            [](CellIndex a, CellIndex b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  double sx = 0.0;
  double sy = 0.0;
  for (const CellIndex& c : f.cells) {
    const Point2 p = map.cell_center(c);
    sx += p.x;
    sy += p.y;
  }
  const double n = static_cast<double>(f.cells.size());
  f.centroid = {sx / n, sy / n};
  return f;
}

}  // namespace botlab::explore
