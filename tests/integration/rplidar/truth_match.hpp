#pragma once
// Matching a driver's lidar_t against the rays the emulator sent: each published ray must be one
// that was sent (same sample: nearest in time with the same angle), its angle and range within the
// protocol's quantisation, its time within the timing tolerance.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lcmtypes/lidar_t.hpp"
#include "sim/rplidar/emulated_rplidar.hpp"

namespace botlab::rplidar::testing {

struct Tolerance {
  double angle_rad;
  double range_m;
  double time_us;
};
// q6 angles (half a step) and q2 distances for SCAN; mm distances and the q3 compensation's
// half step plus the q6 start angles' for EXPRESS_SCAN.
Tolerance standard_tolerance();
Tolerance express_tolerance();

struct MatchReport {
  uint64_t rays = 0;
  uint64_t matched = 0;
  uint64_t scans = 0;
  double max_angle_error_rad = 0;
  double max_range_error_m = 0;
  double max_time_error_us = 0;
  double sum_time_error_us = 0;
  std::vector<double> time_errors_us;
  std::string first_problem;  // empty when every ray matched
};

class TruthRays {
 public:
  void add(const sim::rplidar::SentRay& ray) { by_time_.emplace(ray.utime, ray); }
  void add(const lcmtypes::lidar_t& msg, bool express);
  size_t size() const { return by_time_.size(); }
  // Checks every ray of `scan`; also that thetas ascend, times increase and utime is the first
  // ray's time.
  void check(const lcmtypes::lidar_t& scan, const Tolerance& tol, MatchReport& report) const;

 private:
  std::multimap<int64_t, sim::rplidar::SentRay> by_time_;
};

}  // namespace botlab::rplidar::testing
