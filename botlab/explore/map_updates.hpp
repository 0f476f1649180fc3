#pragma once
// Keeping the explorer's per-map products up to date where the map changed, instead of
// recomputing them over the whole map on every SLAM map (issue 16: a cycle's cost must not grow
// with the building). Each class equals its full recomputation after every update (unit tests on
// random edits):
//
//  - changed_cells: the cells of a new map that differ from the previous one (a byte comparison
//    in 64-cell blocks: the one pass over the map that is left, ~100x cheaper than any of the
//    recomputations it replaces);
//  - HoleFilledMap: the map with small unknown holes filled, as fill_unknown_holes (frontiers.hpp).
//    A hole's status can change only for unknown regions that contain or touch a changed cell, so
//    only those are flooded, each up to max_hole_cells + 1 cells;
//  - FrontierTracker: the frontier cells and their groups, as find_frontiers. A cell's frontier
//    state depends on it and its 4-neighbours, so only changed cells and their neighbours are
//    re-tested (the idea of K. Keidar and G. A. Kaminka's incremental frontier detection, "Efficient
//    frontier detection for robot exploration", IJRR 33(2), 2014: process only what the new
//    readings touched); the groups are rebuilt from the frontier cells alone, a few thousand.
#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/explore/frontiers.hpp"

namespace botlab::explore {

// Row-major indices of the cells whose log-odds differ; every cell when the geometry differs.
std::vector<std::size_t> changed_cells(const OccupancyGrid& before, const OccupancyGrid& now);
bool same_geometry(const OccupancyGrid& a, const OccupancyGrid& b);

class HoleFilledMap {
 public:
  // max_hole_cells and fill as fill_unknown_holes (fill < 0, else std::invalid_argument).
  explicit HoleFilledMap(int max_hole_cells, CellOdds fill = -1);

  // Takes a new raw map. Returns the cells of map() that may have changed (a superset), or every
  // cell when the geometry changed (full() is then true).
  const std::vector<std::size_t>& update(const OccupancyGrid& raw);
  const OccupancyGrid& map() const { return filled_; }  // the raw map with its holes filled
  const OccupancyGrid& raw() const { return raw_; }
  bool full() const { return full_; }

 private:
  void evaluate_region(std::size_t seed);

  int max_hole_cells_;
  CellOdds fill_;
  bool have_map_ = false;
  bool full_ = true;
  OccupancyGrid raw_;
  OccupancyGrid filled_;
  std::vector<std::size_t> changed_;
  std::vector<uint32_t> mark_;  // == stamp_: visited by the current flood
  uint32_t stamp_ = 0;
  std::vector<std::size_t> region_;
  std::vector<std::size_t> stack_;
};

class FrontierTracker {
 public:
  explicit FrontierTracker(FrontierOptions options = {});

  // `map` differs from the previous call's only at `changed` (any superset); a map of another
  // geometry (or the first) is scanned whole. Returns the frontiers as find_frontiers(map).
  const std::vector<Frontier>& update(const OccupancyGrid& map, const std::vector<std::size_t>& changed);
  const std::vector<Frontier>& frontiers() const { return frontiers_; }
  std::size_t frontier_cells() const { return cells_.size(); }

 private:
  void retest(const OccupancyGrid& map, std::size_t i);

  FrontierOptions options_;
  int width_ = -1;
  int height_ = -1;
  std::vector<uint8_t> is_frontier_;
  std::set<std::size_t> cells_;  // the frontier cells, row-major order
  std::vector<uint32_t> group_mark_;
  uint32_t stamp_ = 0;
  std::vector<Frontier> frontiers_;
};

}  // namespace botlab::explore
