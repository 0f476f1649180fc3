#include "sim/node/sim_messages.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace botlab::sim {

lcmtypes::mbot_encoder_t to_encoder_message(const EncoderReading& r) {
  lcmtypes::mbot_encoder_t m;
  m.utime = r.utime;
  m.leftticks = r.left_ticks;
  m.rightticks = r.right_ticks;
  m.left_delta = saturate_int16(r.left_delta);
  m.right_delta = saturate_int16(r.right_delta);
  return m;
}

lcmtypes::mbot_imu_t to_imu_message(const ImuReading& r) {
  lcmtypes::mbot_imu_t m{};
  m.utime = r.utime;
  m.gyro[2] = static_cast<float>(r.gyro_z_radps * kDegreesPerRadian);
  m.accel[0] = static_cast<float>(r.accel_x_mps2);
  m.accel[1] = static_cast<float>(r.accel_y_mps2);
  m.accel[2] = static_cast<float>(r.accel_z_mps2);
  m.tb_angles[2] = static_cast<float>(r.yaw_rad);
  return m;
}

lcmtypes::odometry_t to_odometry_message(TimestampUs utime, const Pose2& pose) {
  lcmtypes::odometry_t m;
  m.utime = utime;
  m.x = static_cast<float>(pose.x);
  m.y = static_cast<float>(pose.y);
  m.theta = static_cast<float>(pose.theta);
  return m;
}

lcmtypes::lidar_t to_lidar_message(const LidarScan& scan) {
  lcmtypes::lidar_t m;
  m.utime = scan.utime;
  m.num_ranges = static_cast<int32_t>(scan.rays.size());
  m.ranges.reserve(scan.rays.size());
  m.thetas.reserve(scan.rays.size());
  m.times.reserve(scan.rays.size());
  m.intensities.reserve(scan.rays.size());
  for (const LidarRay& r : scan.rays) {
    m.ranges.push_back(static_cast<float>(r.range_m));
    m.thetas.push_back(static_cast<float>(r.theta_rad));
    m.times.push_back(r.utime);
    m.intensities.push_back(static_cast<float>(r.intensity));
  }
  return m;
}

lcmtypes::mbot_motor_command_t to_motor_command_message(const MotorCommand& command) {
  lcmtypes::mbot_motor_command_t m;
  m.utime = command.utime;
  m.trans_v = static_cast<float>(command.a);
  m.angular_v = static_cast<float>(command.b);
  return m;
}

MotorCommand from_motor_command_message(const lcmtypes::mbot_motor_command_t& msg, TimestampUs arrival_us) {
  return MotorCommand::body_velocity(arrival_us, static_cast<double>(msg.trans_v), static_cast<double>(msg.angular_v));
}

}  // namespace botlab::sim
