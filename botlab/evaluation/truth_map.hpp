#pragma once
// The map a run should have made, and how well its map agrees with it (issue 11's "map agreement
// with the map drawn from the corrected poses, registered"): the run's scans drawn with the same
// occupancy mapper (botlab/slam/occupancy_mapper.hpp) from the truth's poses instead of the
// estimate's, then compared cell by cell with the run's final map (compare_maps: the fraction of
// cells known in both maps whose log-odds have the same sign, map_agreement.hpp).
//
// Registration. The truth lives in its own frame; the run's map in the frame of its first pose.
// Each truth pose is moved into the estimate's frame by `truth_to_estimate` before its scan is
// drawn: the rigid motion that best fits the truth trajectory to the estimated one, i.e. the
// absolute trajectory error's best fit (trajectory_metrics.hpp: absolute_trajectory_error(
// compared).truth_to_estimate, Horn's closed form over the positions at the scan times). The
// truth map is drawn on a grid with the run's final map's placement, size and resolution (it does
// not grow: a cell beyond the run's map has nothing to be compared with), so both maps share their
// cells and no resampling blurs the comparison: an estimate equal to the truth up to a rigid
// motion, drawn from the same rays, agrees exactly (1).
//
// Rays. Each scan is filtered as the run filtered it (the same ScanFilterOptions: min range, the
// max range in use, the beyond-max rule) and every ray is cast from one sensor pose, truth pose ∘
// lidar_pose at the scan's utime. That is exact for scans whose rays share one instant (the
// Radish imports); the scan of a sweeping lidar is drawn without the moving-scan correction the
// run may apply within it (BotLab's Sweep turns 0.2 s per scan: the truth map smears by the motion
// in that time).
#include <cstddef>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/slam/lidar_scan.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/scan_projection.hpp"

namespace botlab::evaluation {

struct TruthMapOptions {
  slam::ScanFilterOptions scan;         // as the run used them (its max range)
  slam::OccupancyMapperOptions mapper;  // the run's mapper
  Pose2 lidar_pose;                     // the lidar in the robot frame

  void check() const;  // the scan filter's and the mapper's checks (std::invalid_argument)
};

class TruthMap {
 public:
  // Draws on a blank grid placed as `estimate_map` (its cells are not read).
  TruthMap(const OccupancyGrid& estimate_map, const Pose2& truth_to_estimate, TruthMapOptions options);

  // One scan (std::invalid_argument when it has a scan_problem) seen from `truth_pose`, the
  // robot's truth pose at the scan's utime in the truth's frame.
  void add_scan(const slam::LidarScan& scan, const Pose2& truth_pose);

  const OccupancyGrid& map() const { return map_; }
  std::size_t scans() const { return scans_; }
  const Pose2& truth_to_estimate() const { return truth_to_estimate_; }

 private:
  TruthMapOptions options_;
  Pose2 truth_to_estimate_;
  slam::OccupancyMapper mapper_;
  OccupancyGrid map_;
  std::size_t scans_ = 0;
};

// The run's map (a) against the truth map (b), cell for cell: known_only_in_a counts cells only
// the run's map knows, known_only_in_b those only the truth map knows.
MapAgreement agreement_with_truth_map(const OccupancyGrid& estimate_map, const TruthMap& truth_map);

}  // namespace botlab::evaluation
