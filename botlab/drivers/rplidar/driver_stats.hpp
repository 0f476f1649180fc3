#pragma once
// The rplidar_driver's statistics line: rates over the reporting interval, then totals, in the
// manner of mbot_bridge's link statistics.
#include <cstdint>
#include <string>

#include "botlab/drivers/rplidar/driver_link.hpp"

namespace botlab::rplidar {

// Scan end (its last ray's time) to the LCM publish call returning [us].
struct LatencyStats {
  uint64_t count = 0;
  double sum_us = 0.0;
  double max_us = 0.0;
  void add(double us);
  double mean_us() const { return count > 0 ? sum_us / static_cast<double>(count) : 0.0; }
};

// One line: state, byte and revolution rates over interval_s (now minus before), the publish
// latency of the interval, and the error totals.
std::string format_driver_stats(const DriverStats& now, const DriverStats& before, const LatencyStats& interval_latency,
                                double interval_s, DriverState state);

}  // namespace botlab::rplidar
