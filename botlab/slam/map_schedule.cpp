#include "botlab/slam/map_schedule.hpp"

#include <algorithm>

namespace botlab::slam {

double map_interval_s(double map_period_s, double map_bytes_per_s, std::size_t map_cells) {
  if (!(map_bytes_per_s > 0.0)) return map_period_s;
  return std::max(map_period_s, static_cast<double>(map_cells) / map_bytes_per_s);
}

}  // namespace botlab::slam
