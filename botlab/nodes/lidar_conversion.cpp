#include "botlab/nodes/lidar_conversion.hpp"

namespace botlab {

std::optional<slam::LidarScan> scan_from_message(const lcmtypes::lidar_t& msg, slam::AngleConvention convention,
                                                 std::string* error) {
  const auto n = static_cast<std::size_t>(msg.num_ranges < 0 ? 0 : msg.num_ranges);
  if (msg.num_ranges < 0 || msg.ranges.size() != n || msg.thetas.size() != n || msg.times.size() != n) {
    if (error) {
      *error = "num_ranges " + std::to_string(msg.num_ranges) + " but " + std::to_string(msg.ranges.size()) +
               " ranges, " + std::to_string(msg.thetas.size()) + " thetas, " + std::to_string(msg.times.size()) +
               " times";
    }
    return std::nullopt;
  }
  slam::LidarScan scan;
  scan.utime = msg.utime;
  scan.ranges_m = msg.ranges;
  scan.angles_rad = msg.thetas;
  scan.ray_times_us = msg.times;
  scan.convention = convention;
  return scan;
}

}  // namespace botlab
