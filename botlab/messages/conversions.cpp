#include "botlab/messages/conversions.hpp"

#include <cmath>

namespace botlab {

StampedPose2 from_message(const lcmtypes::pose_xyt_t& msg) { return {msg.utime, {msg.x, msg.y, msg.theta}}; }

lcmtypes::pose_xyt_t to_pose_message(const StampedPose2& pose) {
  lcmtypes::pose_xyt_t msg;
  msg.utime = pose.utime;
  msg.x = static_cast<float>(pose.pose.x);
  msg.y = static_cast<float>(pose.pose.y);
  msg.theta = static_cast<float>(pose.pose.theta);
  return msg;
}

std::optional<OccupancyGrid> grid_from_message(const lcmtypes::occupancy_grid_t& msg, std::string* error) {
  auto fail = [error](const std::string& why) -> std::optional<OccupancyGrid> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (msg.width <= 0 || msg.height <= 0) return fail("width and height must be positive");
  if (static_cast<int64_t>(msg.width) * msg.height != msg.num_cells ||
      msg.cells.size() != static_cast<std::size_t>(msg.num_cells)) {
    return fail("num_cells " + std::to_string(msg.num_cells) + " does not match width x height " +
                std::to_string(msg.width) + " x " + std::to_string(msg.height));
  }
  if (!(msg.meters_per_cell > 0.0f) || !std::isfinite(msg.meters_per_cell)) {
    return fail("meters_per_cell must be positive and finite");
  }
  if (!std::isfinite(msg.origin_x) || !std::isfinite(msg.origin_y)) return fail("origin must be finite");
  OccupancyGrid grid(msg.width, msg.height, msg.meters_per_cell, {msg.origin_x, msg.origin_y});
  grid.mutable_cells() = msg.cells;
  return grid;
}

lcmtypes::occupancy_grid_t to_grid_message(const OccupancyGrid& grid, TimestampUs utime) {
  lcmtypes::occupancy_grid_t msg;
  msg.utime = utime;
  msg.origin_x = static_cast<float>(grid.origin().x);
  msg.origin_y = static_cast<float>(grid.origin().y);
  msg.meters_per_cell = static_cast<float>(grid.meters_per_cell());
  msg.width = grid.width();
  msg.height = grid.height();
  msg.num_cells = static_cast<int32_t>(grid.num_cells());
  msg.cells = grid.cells();
  return msg;
}

}  // namespace botlab
