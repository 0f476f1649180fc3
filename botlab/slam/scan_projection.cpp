#include "botlab/slam/scan_projection.hpp"

#include <algorithm>
#include <limits>

#include <cmath>
#include <stdexcept>

namespace botlab::slam {

void ScanFilterOptions::check() const {
  if (!(std::isfinite(min_range_m) && std::isfinite(max_range_m) && min_range_m >= 0.0 && max_range_m > min_range_m)) {
    throw std::invalid_argument("scan ranges: need 0 <= min_range_m < max_range_m (finite)");
  }
}

ScanRayCounts& ScanRayCounts::operator+=(const ScanRayCounts& o) {
  used += o.used;
  hits += o.hits;
  non_finite += o.non_finite;
  no_return += o.no_return;
  too_short += o.too_short;
  beyond_max += o.beyond_max;
  return *this;
}

ProjectedScan project_scan(const LidarScan& scan, const ScanFilterOptions& options,
                           const std::function<Pose2(TimestampUs)>& sensor_pose_at) {
  ProjectedScan out;
  out.rays.reserve(scan.num_rays());
  for (std::size_t i = 0; i < scan.num_rays(); ++i) {
    double range_m = scan.ranges_m[i];
    if (!std::isfinite(range_m)) {
      ++out.counts.non_finite;
      continue;
    }
    if (range_m == 0.0) {
      ++out.counts.no_return;
      continue;
    }
    if (range_m < options.min_range_m) {
      ++out.counts.too_short;
      continue;
    }
    bool hit = true;
    if (range_m > options.max_range_m) {
      ++out.counts.beyond_max;
      if (!options.clear_beyond_max_range) continue;
      range_m = options.max_range_m;
      hit = false;
    }
    const Pose2 sensor = sensor_pose_at(scan.ray_times_us[i]);
    const double angle = sensor.theta + robot_frame_angle(scan.convention, scan.angles_rad[i]);
    const Point2 end{sensor.x + range_m * std::cos(angle), sensor.y + range_m * std::sin(angle)};
    out.rays.push_back({{sensor.x, sensor.y}, end, hit});
    ++out.counts.used;
    out.counts.hits += hit;
  }
  return out;
}

ProjectedScan transform_scan(const ProjectedScan& scan, const Pose2& pose) {
  ProjectedScan out;
  out.counts = scan.counts;
  out.rays.reserve(scan.rays.size());
  for (const ScanRay& r : scan.rays) out.rays.push_back({pose.transform(r.origin), pose.transform(r.end), r.hit});
  return out;
}

RayBounds ray_bounds(const std::vector<ScanRay>& rays) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RayBounds b{{kInf, kInf}, {-kInf, -kInf}};
  for (const ScanRay& r : rays) {
    for (const Point2& p : {r.origin, r.end}) {
      b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)};
      b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
    }
  }
  return b;
}

}  // namespace botlab::slam
