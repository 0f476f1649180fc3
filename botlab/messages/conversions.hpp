#pragma once
// Conversions between LCM messages and the domain types the algorithms use.
#include <optional>
#include <string>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace botlab {

StampedPose2 from_message(const lcmtypes::pose_xyt_t& msg);
lcmtypes::pose_xyt_t to_pose_message(const StampedPose2& pose);

// A grid from a message; nullopt (with the reason in *error) when the message is inconsistent:
// num_cells != width * height, non-positive sizes, a bad cell size or origin.
std::optional<OccupancyGrid> grid_from_message(const lcmtypes::occupancy_grid_t& msg, std::string* error = nullptr);
lcmtypes::occupancy_grid_t to_grid_message(const OccupancyGrid& grid, TimestampUs utime);

}  // namespace botlab
