#include "truth_match.hpp"

#include <cmath>
#include <cstdio>

namespace botlab::rplidar::testing {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double angle_error(double a, double b) {
  double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d < -kPi) d += 2 * kPi;
  return std::abs(d);
}
}  // namespace

// Times: 5 ms to find the sent ray (rays of one angle are a revolution, 100 ms, apart); the clean
// runs assert the measured time error separately, tighter.
Tolerance standard_tolerance() { return {0.5 / 64 * kDeg + 1e-6, 0.000125 + 1e-6, 5000.0}; }
// Start angles are q6 (1/128 deg each, interpolated), the compensation q3 (1/16 deg).
Tolerance express_tolerance() { return {(1.0 / 16 + 2.0 / 128) * kDeg + 1e-6, 0.0005 + 1e-6, 5000.0}; }

void TruthRays::add(const lcmtypes::lidar_t& msg, bool express) {
  for (int i = 0; i < msg.num_ranges; ++i) {
    sim::rplidar::SentRay r;
    r.express = express;
    r.utime = msg.times[static_cast<size_t>(i)];
    r.theta_rad = msg.thetas[static_cast<size_t>(i)];
    r.range_m = msg.ranges[static_cast<size_t>(i)];
    r.intensity = msg.intensities[static_cast<size_t>(i)];
    by_time_.emplace(r.utime, r);
  }
}

void TruthRays::check(const lcmtypes::lidar_t& scan, const Tolerance& tol, MatchReport& report) const {
  ++report.scans;
  const auto problem = [&](const std::string& what) {
    if (report.first_problem.empty()) report.first_problem = what;
  };
  if (scan.num_ranges <= 0 || scan.ranges.size() != static_cast<size_t>(scan.num_ranges) ||
      scan.thetas.size() != scan.ranges.size() || scan.times.size() != scan.ranges.size() ||
      scan.intensities.size() != scan.ranges.size()) {
    problem("array lengths differ from num_ranges");
    return;
  }
  if (scan.utime != scan.times.front()) problem("utime is not the first ray's time");
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    ++report.rays;
    if (i > 0 && !(scan.thetas[i] > scan.thetas[i - 1])) problem("thetas do not ascend at ray " + std::to_string(i));
    if (i > 0 && !(scan.times[i] > scan.times[i - 1])) problem("times do not increase at ray " + std::to_string(i));
    const int64_t t = scan.times[i];
    const double theta = scan.thetas[i];
    // The sent ray of this angle nearest in time.
    const sim::rplidar::SentRay* best = nullptr;
    double best_dt = 1e18;
    for (auto it = by_time_.lower_bound(t - static_cast<int64_t>(tol.time_us) - 1);
         it != by_time_.end() && it->first <= t + static_cast<int64_t>(tol.time_us) + 1; ++it) {
      if (angle_error(it->second.theta_rad, theta) > tol.angle_rad) continue;
      const double dt = std::abs(static_cast<double>(it->first - t));
      if (dt < best_dt) {
        best_dt = dt;
        best = &it->second;
      }
    }
    if (!best) {
      // For the message: the nearest sent ray of this angle and range, at any time.
      double nearest_dt = 1e18;
      for (auto it = by_time_.lower_bound(t - 1'000'000); it != by_time_.end() && it->first <= t + 1'000'000; ++it) {
        if (angle_error(it->second.theta_rad, theta) <= tol.angle_rad &&
            std::abs(it->second.range_m - scan.ranges[i]) <= tol.range_m) {
          nearest_dt = std::min(nearest_dt, static_cast<double>(t - it->first));
        }
      }
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "ray %zu (theta %.5f, range %.4f, t %lld) was never sent (nearest sent ray of that "
                    "angle and range: %.0f us earlier)",
                    i, theta, scan.ranges[i], static_cast<long long>(t), nearest_dt);
      problem(buf);
      continue;
    }
    const double range_error = std::abs(scan.ranges[i] - best->range_m);
    if (range_error > tol.range_m) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "ray %zu: range %.5f, sent %.5f", i, scan.ranges[i], best->range_m);
      problem(buf);
      continue;
    }
    if (!best->express && std::abs(scan.intensities[i] - std::round(best->intensity)) > 0) {
      problem("ray " + std::to_string(i) + ": intensity is not the sent quality");
      continue;
    }
    ++report.matched;
    report.max_angle_error_rad = std::max(report.max_angle_error_rad, angle_error(best->theta_rad, theta));
    report.max_range_error_m = std::max(report.max_range_error_m, range_error);
    report.max_time_error_us = std::max(report.max_time_error_us, best_dt);
    report.sum_time_error_us += best_dt;
    report.time_errors_us.push_back(best_dt);
  }
}

}  // namespace botlab::rplidar::testing
