#pragma once
// A simulator world from a recorded run: the scans drawn from their true poses with SLAM's own
// scan filter and occupancy mapper (botlab/slam/occupancy_mapper.hpp, Probabilistic Robotics
// 9.2), then closed: every cell the lidar never saw (log-odds 0), and every cell it saw as
// occupied, becomes a wall; every cell it saw as free stays free. So the world is exactly what
// the lidar saw, and the robot can drive only where the recording's lidar saw floor.
//
// The world's grid is the bounding box of the observed cells plus `wall_margin_cells` of
// never-observed (so wall) cells on every side: no free cell touches the grid's edge, and the
// simulator (which treats off-grid space as open) has a closed world.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/lidar_scan.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/scan_projection.hpp"

namespace botlab::sim {

struct LogWorldOptions {
  double meters_per_cell = 0.05;  // the world's resolution [m], (0, 1]
  // Rays used: the data README's reference-map convention (every endpoint under 20 m); longer
  // readings and no-returns are dropped, not cleared (scan_projection.hpp).
  slam::ScanFilterOptions scan{0.12, 20.0, false};
  slam::OccupancyMapperOptions mapper;  // BotLab's +3 / -1
  int wall_margin_cells = 2;            // closed cells around the observed box, >= 1
  // Refuse worlds larger than this many cells (before allocating the final grid).
  std::size_t max_cells = std::size_t{64} << 20;

  void check() const;  // std::invalid_argument naming the field
};

// The sensor's true pose in the world frame at a time [us] (each ray is drawn from the pose at
// its own time), or nullopt when the truth does not cover that time.
using TruthAt = std::function<std::optional<Pose2>(TimestampUs)>;

struct LogWorldStats {
  std::size_t scans_drawn = 0;
  std::size_t scans_without_truth = 0;  // some ray's time outside the truth: not drawn
  slam::ScanRayCounts rays;
  std::size_t free_cells = 0;    // cells of the world that are free
  std::size_t wall_cells = 0;    // seen occupied (log-odds > 0)
  std::size_t closed_cells = 0;  // never observed (log-odds 0), made walls
};

struct LogWorld {
  OccupancyGrid drawn;  // the map as drawn (0 = never observed), on the world's grid
  OccupancyGrid world;  // closed: +127 walls, -127 free
  LogWorldStats stats;
};

// Draws every scan from the truth and closes the result. Throws std::invalid_argument for bad options or a
// scan with a scan_problem, std::runtime_error when nothing was observed or the world would be
// larger than max_cells.
LogWorld world_from_scans(const std::vector<slam::LidarScan>& scans, const TruthAt& truth_at,
                          const LogWorldOptions& options = {});

// The closing rule on its own: free (< 0) -> -127, everything else -> +127, same grid.
OccupancyGrid close_unobserved(const OccupancyGrid& drawn);

}  // namespace botlab::sim
