#pragma once
// lidar_t -> slam::LidarScan, at the edge between messages and the SLAM library.
#include <optional>
#include <string>

#include "botlab/slam/lidar_scan.hpp"
#include "lcmtypes/lidar_t.hpp"

namespace botlab {

// The scan in a message, with the sensor's angle convention attached; nullopt (reason in
// *error) when num_ranges disagrees with the array lengths or is negative.
std::optional<slam::LidarScan> scan_from_message(const lcmtypes::lidar_t& msg, slam::AngleConvention convention,
                                                 std::string* error = nullptr);

}  // namespace botlab
