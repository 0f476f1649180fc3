#include "sim/tools/log_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace botlab::sim {

void LogWorldOptions::check() const {
  if (!(std::isfinite(meters_per_cell) && meters_per_cell > 0.0 && meters_per_cell <= 1.0)) {
    throw std::invalid_argument("LogWorldOptions.meters_per_cell: expected a cell size in (0, 1] m");
  }
  scan.check();
  mapper.check();
  if (wall_margin_cells < 1 || wall_margin_cells > 1000) {
    throw std::invalid_argument("LogWorldOptions.wall_margin_cells: expected 1..1000 closed cells around the world");
  }
  if (max_cells == 0) throw std::invalid_argument("LogWorldOptions.max_cells: expected at least 1 cell");
}

namespace {

// The scan's rays from the truth, or nullopt when the truth misses one of its ray times.
std::optional<slam::ProjectedScan> project(const slam::LidarScan& scan, const TruthAt& truth_at,
                                           const slam::ScanFilterOptions& filter) {
  if (const auto why = slam::scan_problem(scan)) throw std::invalid_argument("log world: scan refused: " + *why);
  for (TimestampUs t : scan.ray_times_us) {
    if (!truth_at(t)) return std::nullopt;
  }
  return slam::project_scan(scan, filter, [&](TimestampUs t) { return *truth_at(t); });
}

void check_size(double width_cells, double height_cells, std::size_t max_cells) {
  if (!(width_cells * height_cells <= static_cast<double>(max_cells)) || width_cells > (1 << 20) ||
      height_cells > (1 << 20)) {
    throw std::runtime_error("log world: the scans span " + std::to_string(static_cast<long long>(width_cells)) +
                             " x " + std::to_string(static_cast<long long>(height_cells)) +
                             " cells, more than the limit of " + std::to_string(max_cells) + " cells");
  }
}

}  // namespace

OccupancyGrid close_unobserved(const OccupancyGrid& drawn) {
  OccupancyGrid world(drawn.width(), drawn.height(), drawn.meters_per_cell(), drawn.origin());
  const std::vector<CellOdds>& in = drawn.cells();
  std::vector<CellOdds>& out = world.mutable_cells();
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = in[i] < 0 ? CellOdds{-127} : CellOdds{127};
  return world;
}

LogWorld world_from_scans(const std::vector<slam::LidarScan>& scans, const TruthAt& truth_at,
                          const LogWorldOptions& options) {
  options.check();
  // Pass 1: the box every used ray lies in.
  Point2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point2 hi{-lo.x, -lo.y};
  for (const slam::LidarScan& s : scans) {
    const std::optional<slam::ProjectedScan> p = project(s, truth_at, options.scan);
    if (!p) continue;
    const slam::RayBounds b = slam::ray_bounds(p->rays);
    if (b.lo.x > b.hi.x) continue;
    lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y)};
    hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y)};
  }
  if (!(lo.x <= hi.x)) throw std::runtime_error("log world: no ray within the range limits: nothing was observed");
  const double m = options.meters_per_cell;
  // Whole cells on a lattice through the world origin, one spare cell on each side.
  const Point2 origin{(std::floor(lo.x / m) - 1) * m, (std::floor(lo.y / m) - 1) * m};
  const double width = std::ceil((hi.x - origin.x) / m) + 2;
  const double height = std::ceil((hi.y - origin.y) / m) + 2;
  check_size(width, height, options.max_cells);

  // Pass 2: draw.
  OccupancyGrid canvas(static_cast<int>(width), static_cast<int>(height), m, origin);
  slam::OccupancyMapper mapper(options.mapper);
  LogWorld result;
  for (const slam::LidarScan& s : scans) {
    const std::optional<slam::ProjectedScan> p = project(s, truth_at, options.scan);
    if (!p) {
      ++result.stats.scans_without_truth;
      continue;
    }
    result.stats.rays += p->counts;
    mapper.update(canvas, p->rays);
    ++result.stats.scans_drawn;
  }

  // The observed box, then the margin of closed cells.
  int x0 = canvas.width(), y0 = canvas.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) {
      if (canvas.log_odds({x, y}) == 0) continue;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) throw std::runtime_error("log world: the scans changed no cell: nothing was observed");
  const int k = options.wall_margin_cells;
  const int out_w = x1 - x0 + 1 + 2 * k;
  const int out_h = y1 - y0 + 1 + 2 * k;
  check_size(out_w, out_h, options.max_cells);
  result.drawn = OccupancyGrid(out_w, out_h, m, {origin.x + (x0 - k) * m, origin.y + (y0 - k) * m});
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) result.drawn.set_log_odds({x - x0 + k, y - y0 + k}, canvas.log_odds({x, y}));
  }
  result.world = close_unobserved(result.drawn);
  for (CellOdds v : result.drawn.cells()) {
    if (v < 0)
      ++result.stats.free_cells;
    else if (v > 0)
      ++result.stats.wall_cells;
    else
      ++result.stats.closed_cells;
  }
  return result;
}

}  // namespace botlab::sim
