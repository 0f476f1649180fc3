#include "sim/twin/twin_report.hpp"

#include <algorithm>
#include <cmath>

#include "sim/twin/truth_track.hpp"

namespace botlab::sim::twin {

PoseErrors pose_errors(const std::vector<StampedPose2>& estimates, const std::vector<StampedPose2>& truth,
                       const Pose2& to_world) {
  PoseErrors e;
  if (truth.empty()) return e;
  double sum_position2 = 0.0;
  double sum_heading2 = 0.0;
  for (const StampedPose2& s : estimates) {
    if (s.utime < truth.front().utime || s.utime > truth.back().utime) continue;
    const Pose2 t = *interpolate(truth, s.utime);
    const Pose2 p = to_world.compose(s.pose);
    const double dp = std::hypot(p.x - t.x, p.y - t.y);
    const double dh = std::abs(angle_diff(p.theta, t.theta));
    ++e.compared;
    sum_position2 += dp * dp;
    sum_heading2 += dh * dh;
    e.max_position_m = std::max(e.max_position_m, dp);
    e.max_heading_rad = std::max(e.max_heading_rad, dh);
    e.final_position_m = dp;
  }
  if (e.compared > 0) {
    e.rms_position_m = std::sqrt(sum_position2 / static_cast<double>(e.compared));
    e.rms_heading_rad = std::sqrt(sum_heading2 / static_cast<double>(e.compared));
  }
  return e;
}

MapMeasures map_measures(const OccupancyGrid& slam_map, const OccupancyGrid& world) {
  MapMeasures m;
  m.agreement = evaluation::compare_maps(slam_map, world);
  m.aligned = evaluation::align_maps(slam_map, world);
  // World free cells whose centres fall inside the SLAM map's bounds: how many the map knows.
  uint64_t free_cells = 0;
  uint64_t known = 0;
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      if (world.log_odds({x, y}) >= 0) continue;
      const Point2 c = world.cell_center({x, y});
      const CellIndex cell = slam_map.world_to_cell(c);
      if (!slam_map.contains(cell)) continue;
      ++free_cells;
      known += slam_map.log_odds(cell) != 0;
    }
  }
  m.world_free_known_fraction = free_cells ? static_cast<double>(known) / static_cast<double>(free_cells) : 0.0;
  return m;
}

}  // namespace botlab::sim::twin
