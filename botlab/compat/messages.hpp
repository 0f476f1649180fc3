#pragma once
// The fields of the messages that differ between the two MBot generations, as plain structs:
// BotLab's 2017 set (lcmtypes/) and the current MBot's (lcmtypes/mbot_lcm_msgs/). Field for field
// the LCM definitions, with the units in the names; no LCM here (the node copies fields in and
// out). Messages the two sets share byte for byte (poses, paths, particles, maps, lidar scans,
// acknowledgements) need no struct: see channel_map.hpp.
#include <array>
#include <cstdint>

#include "botlab/common/time.hpp"

namespace botlab::compat {

// ---- BotLab (lcmtypes) ----

// mbot_encoder_t on MBOT_ENCODERS: forward wheel rotation counts positive.
struct BotlabEncoders {
  TimestampUs utime = 0;
  int64_t left_ticks = 0;   // cumulative [ticks]
  int64_t right_ticks = 0;  // cumulative [ticks]
  int16_t left_delta = 0;   // since the previous message [ticks]
  int16_t right_delta = 0;  // since the previous message [ticks]
};

// mbot_imu_t on MBOT_IMU (BotLab's layout).
struct BotlabImu {
  TimestampUs utime = 0;
  std::array<float, 3> gyro_dps{};        // angular rate x, y, z [deg/s]
  std::array<float, 3> accel_mps2{};      // [m/s^2]
  std::array<float, 3> mag_ut{};          // [uT]
  std::array<float, 3> tait_bryan_rad{};  // rotation about x, y, z (roll, pitch, yaw) [rad]
  float temp_c = 0.0f;                    // [deg C]
};

// mbot_motor_command_t on MBOT_MOTOR_COMMAND.
struct BotlabMotorCommand {
  TimestampUs utime = 0;
  float trans_v_mps = 0.0f;      // forward [m/s]
  float angular_v_radps = 0.0f;  // counter-clockwise [rad/s]
};

// exploration_status_t on EXPLORATION_STATUS (BotLab's: with team_number).
struct BotlabExplorationStatus {
  TimestampUs utime = 0;
  int32_t team_number = 0;
  int8_t state = 0;   // BotLab's STATE_* code
  int8_t status = 0;  // BotLab's STATUS_* code
};

// reset_odometry_t on RESET_ODOMETRY (no time stamp).
struct BotlabOdometryReset {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float theta_rad = 0.0f;
};

// ---- current MBot (mbot_lcm_msgs) ----

// mbot_encoders_t on MBOT_ENCODERS: the control board's three motor slots, raw counts (the
// firmware does not apply its per-robot encoder polarity to them).
struct MbotEncoders {
  TimestampUs utime = 0;
  std::array<int64_t, 3> ticks{};        // cumulative, per motor slot [ticks]
  std::array<int32_t, 3> delta_ticks{};  // since the previous message [ticks]
  int32_t delta_time_us = 0;             // since the previous message [us]
};

// mbot_imu_t on MBOT_IMU (the current layout).
struct MbotImu {
  TimestampUs utime = 0;
  std::array<float, 3> gyro_radps{};       // [rad/s]
  std::array<float, 3> accel_mps2{};       // [m/s^2]
  std::array<float, 3> mag_ut{};           // [uT]
  std::array<float, 3> angles_rpy_rad{};   // roll (x), pitch (y), yaw (z) [rad]
  std::array<float, 4> quaternion_wxyz{};  // orientation, w first
  float temp_c = 0.0f;                     // [deg C]
};

// twist2D_t on MBOT_VEL_CMD.
struct MbotTwist2D {
  TimestampUs utime = 0;
  float vx_mps = 0.0f;    // forward [m/s]
  float vy_mps = 0.0f;    // leftward [m/s]; 0 on a differential drive
  float wz_radps = 0.0f;  // counter-clockwise [rad/s]
};

// exploration_status_t on EXPLORATION_STATUS (the current one: no team_number).
struct MbotExplorationStatus {
  TimestampUs utime = 0;
  int8_t state = 0;   // the current set's STATE_* code
  int8_t status = 0;  // the current set's STATUS_* code
};

// pose2D_t on MBOT_ODOMETRY_RESET.
struct MbotPose2D {
  TimestampUs utime = 0;
  float x_m = 0.0f;
  float y_m = 0.0f;
  float theta_rad = 0.0f;
};

}  // namespace botlab::compat
