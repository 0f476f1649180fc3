#include "botlab/slam/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "botlab/common/grid_traversal.hpp"

namespace botlab::slam {

void OccupancyMapperOptions::check() const {
  if (hit_odds < 1 || hit_odds > 127 || miss_odds < 1 || miss_odds > 127) {
    throw std::invalid_argument("mapper: hit_odds and miss_odds must be in 1..127 (got " + std::to_string(hit_odds) +
                                ", " + std::to_string(miss_odds) + ")");
  }
  if (obstacle_min_log_odds < 1 || obstacle_min_log_odds > 127) {
    throw std::invalid_argument("mapper: obstacle_min_log_odds must be in 1..127 (got " +
                                std::to_string(obstacle_min_log_odds) + ")");
  }
  if (!(boundary_margin_m >= 0.0 && boundary_margin_m < 1.0)) {
    throw std::invalid_argument("mapper: boundary_margin_m must be in [0, 1) m (got " +
                                std::to_string(boundary_margin_m) + ")");
  }
  if (!(boundary_margin_noise_factor >= 0.0 && boundary_margin_noise_factor <= 10.0)) {
    throw std::invalid_argument("mapper: boundary_margin_noise_factor must be in [0, 10] (got " +
                                std::to_string(boundary_margin_noise_factor) + ")");
  }
  if (!(boundary_margin_max_cells >= 0.0 && boundary_margin_max_cells <= 1.0)) {
    throw std::invalid_argument("mapper: boundary_margin_max_cells must be in [0, 1] (got " +
                                std::to_string(boundary_margin_max_cells) + ")");
  }
  range_noise.check();
}

namespace {
OccupancyMapperOptions checked(OccupancyMapperOptions options) {
  options.check();
  return options;
}
}  // namespace

OccupancyMapper::OccupancyMapper(OccupancyMapperOptions options)
    : options_(checked(options)), range_noise_(options_.range_noise) {}

double OccupancyMapper::boundary_margin_m(double meters_per_cell) const {
  if (!options_.auto_boundary_margin) return options_.boundary_margin_m;
  const std::optional<double> sigma = range_noise_.sigma_m();
  if (!sigma) return 0.0;
  return std::min(options_.boundary_margin_noise_factor * *sigma, options_.boundary_margin_max_cells * meters_per_cell);
}

namespace {

// The cell a hit ray's hit goes to: the one containing the point `margin_m` beyond its end.
bool hit_cell(const GridFrame& frame, const ScanRay& ray, double margin_m, CellIndex& cell) {
  const double dx = ray.end.x - ray.origin.x, dy = ray.end.y - ray.origin.y;
  const double length = std::hypot(dx, dy);
  if (margin_m <= 0.0 || !(length > 0.0)) return frame.cell_containing(ray.end, cell);
  const double k = margin_m / length;
  return frame.cell_containing({ray.end.x + k * dx, ray.end.y + k * dy}, cell);
}

}  // namespace

MapUpdateStats OccupancyMapper::update(OccupancyGrid& grid, const std::vector<ScanRay>& world_rays) {
  MapUpdateStats stats;
  if (options_.auto_boundary_margin) range_noise_.add(world_rays);
  stats.boundary_margin_m = boundary_margin_m(grid.meters_per_cell());
  if (last_scan_.size() != grid.num_cells()) {
    last_scan_.assign(grid.num_cells(), 0);
    scan_number_ = 0;
  }
  if (++scan_number_ == 0) {  // wrapped after 2^32 scans: restart the numbering
    std::fill(last_scan_.begin(), last_scan_.end(), 0);
    scan_number_ = 1;
  }
  std::vector<CellOdds>& cells = grid.mutable_cells();
  const auto width = static_cast<std::size_t>(grid.width());
  const int obstacle = options_.obstacle_min_log_odds;
  auto state_of = [obstacle](int log_odds) { return log_odds < 0 ? -1 : log_odds >= obstacle ? 1 : 0; };
  auto apply = [&](CellIndex c, int delta) {
    if (!grid.contains(c)) return;
    const std::size_t i = static_cast<std::size_t>(c.y) * width + static_cast<std::size_t>(c.x);
    if (last_scan_[i] == scan_number_) return;
    last_scan_[i] = scan_number_;
    const int before = cells[i];
    const int after = std::clamp(before + delta, -127, 127);
    cells[i] = static_cast<CellOdds>(after);
    stats.occupied_flips += (before > 0) != (after > 0);
    if (state_of(before) != state_of(after)) stats.state_flips.push_back(c);
    stats.obstacle_flips += (before >= obstacle) != (after >= obstacle);
    if (delta > 0) {
      ++stats.cells_hit;
    } else {
      ++stats.cells_missed;
    }
  };
  // Hits first, so that the misses of this scan cannot touch a hit cell.
  const GridFrame frame = grid.frame();
  CellIndex end_cell, hit;
  for (const ScanRay& ray : world_rays) {
    if (!ray.hit || !hit_cell(frame, ray, stats.boundary_margin_m, hit)) continue;
    apply(hit, options_.hit_odds);
    stats.hits_moved_beyond += frame.cell_containing(ray.end, end_cell) && !(end_cell == hit);
  }
  // A hit ray misses the cells before its endpoint's cell, which it hit or leaves unchanged.
  for (const ScanRay& ray : world_rays) {
    if (!frame.cell_containing(ray.end, end_cell)) continue;
    traverse_segment(frame, ray.origin, ray.end, CornerRule::kExact, [&](CellIndex c) {
      if (ray.hit && c == end_cell) return;
      apply(c, -options_.miss_odds);
    });
  }
  return stats;
}

}  // namespace botlab::slam
