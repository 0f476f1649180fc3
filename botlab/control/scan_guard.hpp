#pragma once
// A forward speed limit from the lidar's own returns (issue 16): the map the planner and the
// follower's clearance limit use is SLAM's, published every 0.5-5 s (on a building-sized map SLAM
// sends one every ~5 s) and drawn at SLAM's pose, which can be 5 cm off. A thin wall seen edge-on
// until the robot turned towards it was driven into before the next map came. The guard uses
// only the robot's own scans and odometry, which are locally exact within a second.
//
// Each scan's returns within keep_range_m are kept as points in the odometry frame (placed at the
// odometry pose of their ray's time) for memory_s: the lidar reports nothing nearer than its
// minimum range (0.15 m for the RPLidar A1), so a wall being approached must be remembered from
// the scans before. For a robot at an odometry pose, a kept point ahead (x > 0 in the robot frame)
// whose lateral offset |y| is below band_half_width_m lies in the band the robot sweeps driving
// straight on; the robot may travel x - sqrt(stop_distance_m^2 - y^2) before it is within
// stop_distance_m of the point, and the limit is the speed that stops in that distance at
// decel_mps2: sqrt(2 a d) (0 when d <= 0). Points beside the band (a door jamb 0.17 m to the
// side) do not slow the robot. Turning in place is never limited (the footprint is a circle).
#include <cstddef>
#include <deque>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"

namespace botlab {

struct ScanGuardOptions {
  double band_half_width_m = 0.12;  // the footprint's 0.10 m and 2 cm for the heading's wander
  // Stop this far [m] from a point in the band: above the lidar's 0.15 m minimum range, so a
  // point the robot has stopped for stays in view (and is not forgotten after memory_s).
  double stop_distance_m = 0.17;
  double decel_mps2 = 0.5;    // braking [m/s^2], below the follower's 1 m/s^2 acceleration limit
  double memory_s = 1.0;      // [s] returns are kept
  double keep_range_m = 0.8;  // returns farther [m] cannot limit the speed below 0.4 m/s at 0.5 m/s^2 soon

  void check() const;  // throws std::invalid_argument naming the field
};

class ScanGuard {
 public:
  explicit ScanGuard(ScanGuardOptions options = {});

  // One scan's returns as points in the odometry frame [m], and the scan's time. Scans older than
  // memory_s before the newest are dropped. Non-finite points are ignored.
  void add_scan(TimestampUs utime, const std::vector<Point2>& points_odom);
  // The forward speed limit [m/s] for the robot at odometry pose `pose`; +infinity when no kept
  // point is in the band ahead.
  double speed_limit(const Pose2& pose) const;

  const ScanGuardOptions& options() const { return options_; }
  std::size_t kept_points() const;

 private:
  struct Scan {
    TimestampUs utime;
    std::vector<Point2> points;
  };
  ScanGuardOptions options_;
  std::deque<Scan> scans_;
};

}  // namespace botlab
