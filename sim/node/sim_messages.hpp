#pragma once
// The simulator's outputs as the BotLab LCM messages the real robot sends, and MBOT_MOTOR_COMMAND
// as a command. Doubles become the messages' floats here and nowhere else.
#include "botlab/messages/message_units.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "sim/lib/commands.hpp"
#include "sim/lib/outputs.hpp"

namespace botlab::sim {

// Deltas beyond int16 (impossible at MBot speeds and rates) saturate.
lcmtypes::mbot_encoder_t to_encoder_message(const EncoderReading& reading);
// gyro[2] in deg/s (mbot_imu_t's unit: BotLab's librobotcontrol convention, as in the real
// logs; the firmware itself works in rad/s) and tb_angles[2] (yaw) in rad from the gyro model;
// accel [m/s^2] from the body motion; roll, pitch, the other rates, mag and temp 0.
lcmtypes::mbot_imu_t to_imu_message(const ImuReading& reading);
lcmtypes::odometry_t to_odometry_message(TimestampUs utime, const Pose2& pose);
lcmtypes::lidar_t to_lidar_message(const LidarScan& scan);
// A body-velocity command as BotLab sends it (utime: the command's own time). Only for
// MotorCommand::Kind::kBodyVelocity: the firmware's wheel-speed and duty commands have no
// BotLab message.
lcmtypes::mbot_motor_command_t to_motor_command_message(const MotorCommand& command);
// A received command, stamped with its arrival time on the simulated clock.
MotorCommand from_motor_command_message(const lcmtypes::mbot_motor_command_t& msg, TimestampUs arrival_us);

}  // namespace botlab::sim
