#pragma once
// Turning a lidar scan into line segments in a chosen frame, ray by ray from the sensor pose at
// each ray's own time (the "moving laser scan": BotLab's MovingLaserScan). Which rays count:
//  - NaN / infinite ranges are dropped and counted;
//  - ranges below min_range_m are dropped (0 is the sensor's "no return": counted apart);
//  - ranges above max_range_m are not hits. With clear_beyond_max_range they become free-space
//    rays cut at max_range_m (the obstacle is farther, so the cells up to max range are free);
//    otherwise they are dropped. Default: dropped, as BotLab, because a long reading through a
//    doorway or off a glancing surface is the least reliable one a cheap lidar gives.
#include <cstdint>
#include <functional>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/slam/lidar_scan.hpp"

namespace botlab::slam {

struct ScanFilterOptions {
  double min_range_m = 0.12;  // shorter rays hit the robot itself or are noise
  double max_range_m = 5.0;   // longer rays are not hits
  bool clear_beyond_max_range = false;

  void check() const;  // throws std::invalid_argument unless 0 <= min < max, finite
};

struct ScanRay {
  Point2 origin;  // sensor position when the ray was measured
  Point2 end;     // the endpoint (hit), or the point at max range (free-space ray)
  bool hit = false;
};

struct ScanRayCounts {
  uint64_t used = 0;  // rays projected (hits + free-space rays)
  uint64_t hits = 0;
  uint64_t non_finite = 0;  // NaN or infinite range, dropped
  uint64_t no_return = 0;   // range exactly 0, dropped
  uint64_t too_short = 0;   // 0 < range < min_range_m, dropped
  uint64_t beyond_max = 0;  // range > max_range_m (free-space ray or dropped)

  ScanRayCounts& operator+=(const ScanRayCounts& o);
};

struct ProjectedScan {
  std::vector<ScanRay> rays;
  ScanRayCounts counts;
};

// Projects every ray of `scan` (which must have no scan_problem) from the sensor pose
// `sensor_pose_at(ray time)`, expressed in whatever frame that function uses.
ProjectedScan project_scan(const LidarScan& scan, const ScanFilterOptions& options,
                           const std::function<Pose2(TimestampUs)>& sensor_pose_at);

// The bounding box [lo, hi] of every ray's origin and end; infinite (lo > hi) when there are none.
struct RayBounds {
  Point2 lo;
  Point2 hi;
};
RayBounds ray_bounds(const std::vector<ScanRay>& rays);

// The same rays expressed through `pose` (each point p becomes pose.transform(p)).
ProjectedScan transform_scan(const ProjectedScan& scan, const Pose2& pose);

}  // namespace botlab::slam
