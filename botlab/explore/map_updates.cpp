#include "botlab/explore/map_updates.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "botlab/explore/grid_neighbours.hpp"

namespace botlab::explore {
namespace {

std::vector<std::size_t> all_cells(const OccupancyGrid& map) {
  std::vector<std::size_t> all(map.num_cells());
  std::iota(all.begin(), all.end(), std::size_t{0});
  return all;
}

}  // namespace

bool same_geometry(const OccupancyGrid& a, const OccupancyGrid& b) {
  return a.width() == b.width() && a.height() == b.height() && a.meters_per_cell() == b.meters_per_cell() &&
         a.origin().x == b.origin().x && a.origin().y == b.origin().y;
}

std::vector<std::size_t> changed_cells(const OccupancyGrid& before, const OccupancyGrid& now) {
  if (!same_geometry(before, now)) return all_cells(now);
  std::vector<std::size_t> out;
  const CellOdds* a = before.cells().data();
  const CellOdds* b = now.cells().data();
  const std::size_t n = now.num_cells();
  constexpr std::size_t kBlock = 64;
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t len = std::min(kBlock, n - start);
    if (std::memcmp(a + start, b + start, len) == 0) continue;
    for (std::size_t i = start; i < start + len; ++i) {
      if (a[i] != b[i]) out.push_back(i);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// HoleFilledMap

HoleFilledMap::HoleFilledMap(int max_hole_cells, CellOdds fill) : max_hole_cells_(max_hole_cells), fill_(fill) {
  if (fill >= 0) throw std::invalid_argument("HoleFilledMap: fill must be a free (< 0) value");
}

const std::vector<std::size_t>& HoleFilledMap::update(const OccupancyGrid& raw) {
  if (!have_map_ || !same_geometry(raw, raw_)) {
    raw_ = raw;
    filled_ = raw;
    fill_unknown_holes(filled_, max_hole_cells_, fill_);
    have_map_ = true;
    full_ = true;
    changed_ = all_cells(raw);
    mark_.assign(raw.num_cells(), 0);
    stamp_ = 0;
    return changed_;
  }
  full_ = false;
  const std::vector<std::size_t> raw_changed = changed_cells(raw_, raw);
  raw_ = raw;
  changed_ = raw_changed;
  if (max_hole_cells_ <= 0) {
    for (std::size_t i : raw_changed) filled_.mutable_cells()[i] = raw.cells()[i];
    return changed_;
  }
  // Known cells take the raw value; unknown ones start unknown and are decided by their region.
  std::vector<CellOdds>& out = filled_.mutable_cells();
  for (std::size_t i : raw_changed) out[i] = raw.cells()[i];
  const int w = raw.width();
  const int h = raw.height();
  for (std::size_t c : raw_changed) {
    evaluate_region(c);
    for_each_neighbour4(c, w, h, [&](std::size_t n) { evaluate_region(n); });
  }
  return changed_;
}

// Decides the unknown region (4-connected, of the raw map) containing `seed`: a hole of at most
// max_hole_cells cells is filled; a larger region is unknown, so any cells of it that were filled
// as part of an earlier, smaller hole are emptied (they are reached from the seed through filled
// cells: an old hole touches the cell whose change merged it into the region).
void HoleFilledMap::evaluate_region(std::size_t seed) {
  const std::vector<CellOdds>& raw = raw_.cells();
  if (raw[seed] != 0) return;
  std::vector<CellOdds>& out = filled_.mutable_cells();
  const int w = raw_.width();
  const int h = raw_.height();
  auto next_stamp = [&] {
    if (++stamp_ == 0) {
      std::fill(mark_.begin(), mark_.end(), 0);
      stamp_ = 1;
    }
  };
  auto neighbours = [&](std::size_t i, auto&& visit) { for_each_neighbour4(i, w, h, visit); };
  // The region, up to one cell more than a hole may have.
  next_stamp();
  const std::size_t limit = static_cast<std::size_t>(max_hole_cells_);
  region_.assign(1, seed);
  mark_[seed] = stamp_;
  for (std::size_t head = 0; head < region_.size() && region_.size() <= limit; ++head) {
    neighbours(region_[head], [&](std::size_t n) {
      if (raw[n] != 0 || mark_[n] == stamp_ || region_.size() > limit) return;
      mark_[n] = stamp_;
      region_.push_back(n);
    });
  }
  if (region_.size() <= limit) {
    for (std::size_t i : region_) {
      if (out[i] != fill_) {
        out[i] = fill_;
        changed_.push_back(i);
      }
    }
    return;
  }
  // Too large: empty the filled cells connected to the seed.
  next_stamp();
  stack_.assign(1, seed);
  mark_[seed] = stamp_;
  while (!stack_.empty()) {
    const std::size_t i = stack_.back();
    stack_.pop_back();
    if (out[i] != 0) {
      out[i] = 0;
      changed_.push_back(i);
    }
    neighbours(i, [&](std::size_t n) {
      if (raw[n] != 0 || out[n] != fill_ || mark_[n] == stamp_) return;
      mark_[n] = stamp_;
      stack_.push_back(n);
    });
  }
}

// ---------------------------------------------------------------------------------------------
// FrontierTracker

FrontierTracker::FrontierTracker(FrontierOptions options) : options_(options) { options_.check(); }

void FrontierTracker::retest(const OccupancyGrid& map, std::size_t i) {
  const int w = map.width();
  const CellIndex c{static_cast<int>(i % static_cast<std::size_t>(w)),
                    static_cast<int>(i / static_cast<std::size_t>(w))};
  const bool now = is_frontier_cell(map, c);
  if (now == (is_frontier_[i] != 0)) return;
  is_frontier_[i] = now;
  if (now) {
    cells_.insert(i);
  } else {
    cells_.erase(i);
  }
}

const std::vector<Frontier>& FrontierTracker::update(const OccupancyGrid& map,
                                                     const std::vector<std::size_t>& changed) {
  const int w = map.width();
  const int h = map.height();
  const std::size_t n = map.num_cells();
  if (w != width_ || h != height_) {
    width_ = w;
    height_ = h;
    is_frontier_.assign(n, 0);
    group_mark_.assign(n, 0);
    stamp_ = 0;
    cells_.clear();
    for (std::size_t i = 0; i < n; ++i) retest(map, i);
  } else {
    for (std::size_t i : changed) {
      if (i >= n) throw std::invalid_argument("FrontierTracker::update: changed cell index outside the map");
      retest(map, i);
      const int x = static_cast<int>(i % static_cast<std::size_t>(w));
      const int y = static_cast<int>(i / static_cast<std::size_t>(w));
      if (x > 0) retest(map, i - 1);
      if (x + 1 < w) retest(map, i + 1);
      if (y > 0) retest(map, i - static_cast<std::size_t>(w));
      if (y + 1 < h) retest(map, i + static_cast<std::size_t>(w));
    }
  }
  // Groups in row-major order of their first cell, as find_frontiers.
  if (++stamp_ == 0) {
    std::fill(group_mark_.begin(), group_mark_.end(), 0);
    stamp_ = 1;
  }
  frontiers_.clear();
  std::vector<std::size_t> stack;
  for (std::size_t first : cells_) {
    if (group_mark_[first] == stamp_) continue;
    std::vector<CellIndex> group;
    group_mark_[first] = stamp_;
    stack.assign(1, first);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % static_cast<std::size_t>(w));
      const int y = static_cast<int>(i / static_cast<std::size_t>(w));
      group.push_back({x, y});
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j =
              static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx);
          if (!is_frontier_[j] || group_mark_[j] == stamp_) continue;
          group_mark_[j] = stamp_;
          stack.push_back(j);
        }
      }
    }
    if (std::optional<Frontier> f = make_frontier(map, std::move(group), options_)) frontiers_.push_back(std::move(*f));
  }
  return frontiers_;
}

}  // namespace botlab::explore
