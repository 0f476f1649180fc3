#include "botlab/control/scan_guard.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace botlab {

void ScanGuardOptions::check() const {
  const std::pair<const char*, double> positive[] = {{"band_half_width_m", band_half_width_m},
                                                     {"stop_distance_m", stop_distance_m},
                                                     {"decel_mps2", decel_mps2},
                                                     {"memory_s", memory_s},
                                                     {"keep_range_m", keep_range_m}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("ScanGuardOptions: ") + name + " must be positive and finite");
    }
  }
  if (stop_distance_m < band_half_width_m) {
    throw std::invalid_argument("ScanGuardOptions: stop_distance_m must be at least band_half_width_m");
  }
}

ScanGuard::ScanGuard(ScanGuardOptions options) : options_(options) { options_.check(); }

void ScanGuard::add_scan(TimestampUs utime, const std::vector<Point2>& points_odom) {
  Scan scan{utime, {}};
  for (const Point2& p : points_odom) {
    if (std::isfinite(p.x) && std::isfinite(p.y)) scan.points.push_back(p);
  }
  scans_.push_back(std::move(scan));
  const auto memory_us = static_cast<TimestampUs>(options_.memory_s * 1e6);
  while (!scans_.empty() && scans_.front().utime + memory_us < utime) scans_.pop_front();
}

std::size_t ScanGuard::kept_points() const {
  std::size_t n = 0;
  for (const Scan& s : scans_) n += s.points.size();
  return n;
}

double ScanGuard::speed_limit(const Pose2& pose) const {
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double band = options_.band_half_width_m;
  const double stop_sq = options_.stop_distance_m * options_.stop_distance_m;
  double travel_m = std::numeric_limits<double>::infinity();
  for (const Scan& scan : scans_) {
    for (const Point2& p : scan.points) {
      const double dx = p.x - pose.x;
      const double dy = p.y - pose.y;
      const double ahead = c * dx + s * dy;
      const double side = -s * dx + c * dy;
      if (ahead <= 0.0 || std::abs(side) >= band) continue;
      travel_m = std::min(travel_m, ahead - std::sqrt(stop_sq - side * side));
    }
  }
  if (!std::isfinite(travel_m)) return travel_m;
  return travel_m <= 0.0 ? 0.0 : std::sqrt(2.0 * options_.decel_mps2 * travel_m);
}

}  // namespace botlab
