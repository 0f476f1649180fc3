#pragma once
// The twin's measures: how far pose estimates are from the truth, and how far the map SLAM made
// agrees with the world the robot drove in. Plain types; the program gathers them from LCM.
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/evaluation/map_agreement.hpp"

namespace botlab::sim::twin {

struct PoseErrors {
  size_t compared = 0;  // estimates within the truth's time span
  double rms_position_m = 0.0;
  double max_position_m = 0.0;
  double final_position_m = 0.0;  // of the last estimate compared
  double rms_heading_rad = 0.0;
  double max_heading_rad = 0.0;
};

// Each estimate against the truth interpolated at the estimate's utime (both on the host clock),
// after moving the estimate into the world frame by `to_world` (identity for SLAM_POSE, which
// starts at the start pose; the start pose for ODOMETRY, which starts at 0). Estimates before
// the first truth sample or after the last are not compared.
PoseErrors pose_errors(const std::vector<StampedPose2>& estimates, const std::vector<StampedPose2>& truth,
                       const Pose2& to_world = {});

struct MapMeasures {
  evaluation::MapAgreement agreement;      // the SLAM map's cells against the world's, same frame
  evaluation::AlignedAgreement aligned;    // the same after the best small rigid motion
  double world_free_known_fraction = 0.0;  // world free cells inside the map's bounds that the map knows
};

MapMeasures map_measures(const OccupancyGrid& slam_map, const OccupancyGrid& world);

}  // namespace botlab::sim::twin
