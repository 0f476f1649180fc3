#include "botlab/evaluation/truth_map.hpp"

#include <stdexcept>
#include <utility>

namespace botlab::evaluation {

namespace {

TruthMapOptions checked(TruthMapOptions options) {
  options.check();
  return options;
}

}  // namespace

void TruthMapOptions::check() const {
  scan.check();
  mapper.check();
}

TruthMap::TruthMap(const OccupancyGrid& estimate_map, const Pose2& truth_to_estimate, TruthMapOptions options)
    : options_(checked(std::move(options))),
      truth_to_estimate_(truth_to_estimate),
      mapper_(options_.mapper),
      map_(estimate_map.width(), estimate_map.height(), estimate_map.meters_per_cell(), estimate_map.origin()) {}

void TruthMap::add_scan(const slam::LidarScan& scan, const Pose2& truth_pose) {
  if (const auto why = slam::scan_problem(scan)) throw std::invalid_argument("truth map: scan refused: " + *why);
  const Pose2 sensor = truth_to_estimate_.compose(truth_pose).compose(options_.lidar_pose);
  const slam::ProjectedScan rays = slam::project_scan(scan, options_.scan, [&](TimestampUs) { return sensor; });
  mapper_.update(map_, rays.rays);
  ++scans_;
}

MapAgreement agreement_with_truth_map(const OccupancyGrid& estimate_map, const TruthMap& truth_map) {
  return compare_maps(estimate_map, truth_map.map());
}

}  // namespace botlab::evaluation
