#include "botlab/planning/distance_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace botlab::planning {
namespace {

constexpr int64_t kInf = kNoObstacleSquaredCells;
constexpr int32_t kNoObstacleInColumn = std::numeric_limits<int32_t>::max();
// Largest width or height: keeps every product in squared_edt_1d below 2^63.
constexpr int kMaxSide = 1 << 20;

// Lower envelope of the parabolas y = (x - q)^2 + f[q] over the q with finite f, evaluated at
// every x in [0, n): Felzenszwalb & Huttenlocher (2012), algorithm DT(f), in exact integers.
// The abscissa where parabola q overtakes the envelope's last parabola v is the fraction
// s = ((f[q] + q^2) - (f[v] + v^2)) / (2 (q - v)), kept as numerator and (positive) denominator
// and compared by cross-multiplication, so no division and no rounding: with f, q <= 2^20 the
// numerators stay below 2^42 and the products below 2^63. `vertex`, `start_num` and `start_den`
// are scratch of size n. `out` receives squared distances, `out_m` the distances in metres.
void squared_edt_1d(const int64_t* f, int n, double meters_per_cell, int64_t* out, float* out_m, int* vertex,
                    int64_t* start_num, int64_t* start_den) {
  int k = -1;  // index of the rightmost parabola of the envelope so far
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const int64_t fq = f[q] + int64_t{q} * q;
    int64_t num = 0, den = 1;
    while (k >= 0) {
      const int v = vertex[k];
      num = fq - (f[v] + int64_t{v} * v);
      den = 2 * int64_t{q - v};
      // Parabola v is nowhere lowest any more when it is overtaken before it starts
      // (s <= start[k]); the first parabola starts at -infinity and always stays.
      if (k == 0 || num * start_den[k] > start_num[k] * den) break;
      --k;
    }
    ++k;
    vertex[k] = q;
    start_num[k] = num;
    start_den[k] = den;
  }
  if (k < 0) {
    std::fill(out, out + n, kInf);
    std::fill(out_m, out_m + n, std::numeric_limits<float>::infinity());
    return;
  }
  int j = 0;
  for (int x = 0; x < n; ++x) {
    while (j < k && start_num[j + 1] < int64_t{x} * start_den[j + 1]) ++j;
    const int64_t dx = x - vertex[j];
    const int64_t sq = dx * dx + f[vertex[j]];
    out[x] = sq;
    out_m[x] = static_cast<float>(std::sqrt(static_cast<double>(sq)) * meters_per_cell);
  }
}

// The smallest box holding `cells` (row-major indices of a w-wide grid); empty (x1 < x0) when
// there are none.
CellBox bounding_box(const std::vector<std::size_t>& cells, int w, int h) {
  CellBox box{w, h, -1, -1};
  for (std::size_t p : cells) {
    const int px = static_cast<int>(p % static_cast<std::size_t>(w));
    const int py = static_cast<int>(p / static_cast<std::size_t>(w));
    box.x0 = std::min(box.x0, px);
    box.y0 = std::min(box.y0, py);
    box.x1 = std::max(box.x1, px);
    box.y1 = std::max(box.y1, py);
  }
  return box;
}

// `box` grown by `margin` cells on every side, clipped to the w x h grid.
CellBox grown(const CellBox& box, int margin, int w, int h) {
  return {std::max(0, box.x0 - margin), std::max(0, box.y0 - margin), std::min(w - 1, box.x1 + margin),
          std::min(h - 1, box.y1 + margin)};
}

}  // namespace

int64_t max_blocked_squared_cells(double radius_m, double meters_per_cell) {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw std::invalid_argument("robot radius must be finite and >= 0, got " + std::to_string(radius_m));
  }
  if (!std::isfinite(meters_per_cell) || !(meters_per_cell > 0.0)) {
    throw std::invalid_argument("meters_per_cell must be positive and finite");
  }
  const double radius_cells = radius_m / meters_per_cell;
  // Squared distances up to (radius_cells * (1 + 1e-9))^2 are blocked.
  const double limit = radius_cells * radius_cells * (1.0 + 2e-9);
  if (limit >= 9.0e18) return kInf - 1;  // no finite distance is clear of such a radius
  return static_cast<int64_t>(std::floor(limit));
}

void DistanceGridOptions::check() const {
  if (obstacle_min_log_odds < -127 || obstacle_min_log_odds > 128) {
    throw std::invalid_argument("DistanceGridOptions::obstacle_min_log_odds must be in [-127, 128], got " +
                                std::to_string(obstacle_min_log_odds));
  }
}

DistanceGrid::DistanceGrid(const OccupancyGrid& map, const DistanceGridOptions& options) : options_(options) {
  options.check();
  update(map);
}

void DistanceGrid::update(const OccupancyGrid& map) {
  if (map.width() > kMaxSide || map.height() > kMaxSide) {
    throw std::invalid_argument("DistanceGrid: maps wider or taller than 2^20 cells are not supported");
  }
  width_ = map.width();
  height_ = map.height();
  geometry_ = map.frame();
  const std::size_t n = map.num_cells();
  squared_cells_.resize(n);
  distance_m_.resize(n);
  if (n == 0) return;
  transform_window(map, 0, 0, width_, height_, squared_cells_.data(), distance_m_.data());
}

void DistanceGrid::transform_window(const OccupancyGrid& map, int x0, int y0, int ww, int wh, int64_t* out_sq,
                                    float* out_m) {
  // Column pass, done row by row so memory is read in order: the distance [cells] to the nearest
  // obstacle above (then below) in the same column of the window, kNoObstacleInColumn for none.
  const auto& cells = map.cells();
  const std::size_t map_w = static_cast<std::size_t>(map.width());
  const std::size_t w = static_cast<std::size_t>(ww);
  const std::size_t n = w * static_cast<std::size_t>(wh);
  const int threshold = options_.obstacle_min_log_odds;
  auto at = [&](std::size_t row, std::size_t x) {
    return cells[(static_cast<std::size_t>(y0) + row) * map_w + static_cast<std::size_t>(x0) + x];
  };
  column_.resize(n);
  int32_t* col = column_.data();
  for (std::size_t x = 0; x < w; ++x) col[x] = at(0, x) >= threshold ? 0 : kNoObstacleInColumn;
  for (std::size_t r = 1; r < static_cast<std::size_t>(wh); ++r) {
    const std::size_t row = r * w;
    for (std::size_t x = 0; x < w; ++x) {
      const int32_t above = col[row - w + x];
      col[row + x] = at(r, x) >= threshold ? 0 : above == kNoObstacleInColumn ? kNoObstacleInColumn : above + 1;
    }
  }
  for (std::size_t row = n - w; row >= w; row -= w) {
    for (std::size_t x = 0; x < w; ++x) {
      const int32_t below = col[row + x];
      int32_t& here = col[row - w + x];
      if (below != kNoObstacleInColumn && below + 1 < here) here = below + 1;
    }
  }

  // Row pass: squared column distances, then the 1-D squared EDT along each row.
  row_input_.resize(w);
  envelope_vertex_.resize(w);
  envelope_num_.resize(w);
  envelope_den_.resize(w);
  for (std::size_t row = 0; row < n; row += w) {
    for (std::size_t x = 0; x < w; ++x) {
      const int64_t c = col[row + x];
      row_input_[x] = c == kNoObstacleInColumn ? kInf : c * c;
    }
    squared_edt_1d(row_input_.data(), ww, geometry_.meters_per_cell, out_sq + row, out_m + row, envelope_vertex_.data(),
                   envelope_num_.data(), envelope_den_.data());
  }
}

DistanceUpdateStats DistanceGrid::update(const OccupancyGrid& map, const std::vector<std::size_t>& changed) {
  DistanceUpdateStats stats;
  stats.changed_cells = changed.size();
  const std::size_t n = map.num_cells();
  auto full = [&] {
    update(map);
    stats.full = true;
    stats.window_cells = n;
    return stats;
  };
  if (map.width() != width_ || map.height() != height_ || map.frame() != geometry_ || n == 0) {
    return full();
  }
  find_flipped_cells(map, changed);
  stats.flipped_cells = flips_.size();
  if (flips_.empty()) return stats;
  double max_old_cells = 0.0;
  if (!find_affected_cells(max_old_cells)) return full();
  stats.affected_cells = affected_.size();
  recompute_affected_cells(map, max_old_cells, stats);
  return stats;
}

void DistanceGrid::find_flipped_cells(const OccupancyGrid& map, const std::vector<std::size_t>& changed) {
  const std::size_t n = map.num_cells();
  const auto& cells = map.cells();
  const int threshold = options_.obstacle_min_log_odds;
  flips_.clear();
  for (std::size_t i : changed) {
    if (i >= n) throw std::invalid_argument("DistanceGrid::update: changed cell index outside the map");
    if ((cells[i] >= threshold) != (squared_cells_[i] == 0)) flips_.push_back(i);
  }
}

bool DistanceGrid::find_affected_cells(double& max_old_cells) {
  const std::size_t n = squared_cells_.size();
  if (affected_mark_.size() != n) {
    affected_mark_.assign(n, 0);
    visit_mark_.assign(n, 0);
    epoch_ = 0;
    visit_id_ = 0;
  }
  if (++epoch_ == 0) {
    std::fill(affected_mark_.begin(), affected_mark_.end(), 0);
    epoch_ = 1;
  }
  affected_.clear();
  for (std::size_t f : flips_) {
    if (!flood_from_flip(f, max_old_cells)) return false;
  }
  return true;
}

bool DistanceGrid::flood_from_flip(std::size_t f, double& max_old_cells) {
  constexpr double kSlackCells = 1.5;
  const std::size_t n = squared_cells_.size();
  const int w = width_;
  const int h = height_;
  if (++visit_id_ == 0) {
    std::fill(visit_mark_.begin(), visit_mark_.end(), 0);
    visit_id_ = 1;
  }
  const int fx = static_cast<int>(f % static_cast<std::size_t>(w));
  const int fy = static_cast<int>(f / static_cast<std::size_t>(w));
  stack_.assign(1, f);
  visit_mark_[f] = visit_id_;
  while (!stack_.empty()) {
    const std::size_t p = stack_.back();
    stack_.pop_back();
    const int64_t old_sq = squared_cells_[p];
    if (old_sq == kInf) return false;  // the old map had no obstacle: every cell moves
    if (affected_mark_[p] != epoch_) {
      affected_mark_[p] = epoch_;
      affected_.push_back(p);
      if (affected_.size() > n / 2) return false;
      max_old_cells = std::max(max_old_cells, std::sqrt(static_cast<double>(old_sq)));
    }
    const int px = static_cast<int>(p % static_cast<std::size_t>(w));
    const int py = static_cast<int>(p / static_cast<std::size_t>(w));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = px + dx;
        const int qy = py + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
        const std::size_t q = static_cast<std::size_t>(qy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(qx);
        if (visit_mark_[q] == visit_id_) continue;
        visit_mark_[q] = visit_id_;
        const double to_flip = std::hypot(static_cast<double>(qx - fx), static_cast<double>(qy - fy));
        const int64_t q_sq = squared_cells_[q];
        if (q_sq != kInf && to_flip > std::sqrt(static_cast<double>(q_sq)) + kSlackCells) continue;
        stack_.push_back(q);
      }
    }
  }
  return true;
}

void DistanceGrid::recompute_affected_cells(const OccupancyGrid& map, double max_old_cells,
                                            DistanceUpdateStats& stats) {
  const CellBox box = bounding_box(affected_, width_, height_);
  int margin = static_cast<int>(std::ceil(max_old_cells)) + 2;
  for (;;) {
    ++stats.passes;
    const CellBox window = grown(box, margin, width_, height_);
    const int ww = window.x1 - window.x0 + 1;
    const int wh = window.y1 - window.y0 + 1;
    const std::size_t wn = static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh);
    window_sq_.resize(wn);
    window_m_.resize(wn);
    transform_window(map, window.x0, window.y0, ww, wh, window_sq_.data(), window_m_.data());
    stats.window_cells += wn;
    if (window_is_exact(window)) {
      copy_window_to_affected_cells(window);
      return;
    }
    margin *= 2;
  }
}

bool DistanceGrid::window_is_exact(const CellBox& window) const {
  const int w = width_;
  const int h = height_;
  const int x0 = window.x0, y0 = window.y0, x1 = window.x1, y1 = window.y1;
  if (x0 == 0 && y0 == 0 && x1 == w - 1 && y1 == h - 1) return true;  // the whole map
  const int ww = x1 - x0 + 1;
  for (std::size_t p : affected_) {
    const int px = static_cast<int>(p % static_cast<std::size_t>(w));
    const int py = static_cast<int>(p / static_cast<std::size_t>(w));
    // Cells to the nearest cell outside the window, over the sides that are not the map's edge.
    int64_t outside = kInf;
    if (x0 > 0) outside = std::min<int64_t>(outside, px - x0 + 1);
    if (y0 > 0) outside = std::min<int64_t>(outside, py - y0 + 1);
    if (x1 < w - 1) outside = std::min<int64_t>(outside, x1 - px + 1);
    if (y1 < h - 1) outside = std::min<int64_t>(outside, y1 - py + 1);
    const int64_t sq = window_sq_[static_cast<std::size_t>(py - y0) * static_cast<std::size_t>(ww) +
                                  static_cast<std::size_t>(px - x0)];
    if (sq == kInf || sq > outside * outside) return false;
  }
  return true;
}

void DistanceGrid::copy_window_to_affected_cells(const CellBox& window) {
  const int w = width_;
  const int ww = window.x1 - window.x0 + 1;
  for (std::size_t p : affected_) {
    const int px = static_cast<int>(p % static_cast<std::size_t>(w));
    const int py = static_cast<int>(p / static_cast<std::size_t>(w));
    const std::size_t k = static_cast<std::size_t>(py - window.y0) * static_cast<std::size_t>(ww) +
                          static_cast<std::size_t>(px - window.x0);
    squared_cells_[p] = window_sq_[k];
    distance_m_[p] = window_m_[k];
  }
}

bool DistanceGrid::is_clear(CellIndex c, double radius_m) const {
  return contains(c) && squared_cells(c) > max_blocked_squared_cells(radius_m, geometry_.meters_per_cell);
}

}  // namespace botlab::planning
