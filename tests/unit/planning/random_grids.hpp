#pragma once
// Seeded random occupancy grids for the planning property tests.
#include <cstdint>
#include <random>

#include "botlab/common/occupancy_grid.hpp"

namespace botlab::planning::test {

// Each cell occupied (+100) with p_occupied, unknown (0) with p_unknown, else free (-100).
inline OccupancyGrid random_grid(int width, int height, double p_occupied, double p_unknown, uint32_t seed,
                                 double meters_per_cell = 0.05, Point2 origin = {-1.0, -2.0}) {
  OccupancyGrid grid(width, height, meters_per_cell, origin);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double r = u(rng);
      grid.set_log_odds({x, y}, r < p_occupied ? 100 : (r < p_occupied + p_unknown ? 0 : -100));
    }
  }
  return grid;
}

// All cells free.
inline OccupancyGrid free_grid(int width, int height, double meters_per_cell = 0.05) {
  OccupancyGrid grid(width, height, meters_per_cell, {0.0, 0.0});
  for (auto& c : grid.mutable_cells()) c = -100;
  return grid;
}

}  // namespace botlab::planning::test
