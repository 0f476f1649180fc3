#pragma once
// A log event decoded into its typed message, chosen by fingerprint (and, for the two types
// that share one, by channel: ODOMETRY decodes as odometry_t, other channels as pose_xyt_t).
#include <variant>

#include "botlab/messages/log_file.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/reset_odometry_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "lcmtypes/timestamp_t.hpp"

namespace botlab {

// std::monostate: the fingerprint is unknown, or the bytes do not decode as its type.
using TypedMessage = std::variant<std::monostate, lcmtypes::pose_xyt_t, lcmtypes::odometry_t, lcmtypes::lidar_t,
                                  lcmtypes::mbot_encoder_t, lcmtypes::mbot_imu_t, lcmtypes::mbot_motor_command_t,
                                  lcmtypes::occupancy_grid_t, lcmtypes::particles_t, lcmtypes::robot_path_t,
                                  lcmtypes::exploration_status_t, lcmtypes::timestamp_t, lcmtypes::reset_odometry_t,
                                  lcmtypes::message_received_t>;

TypedMessage decode_typed(const LogEvent& event);

}  // namespace botlab
