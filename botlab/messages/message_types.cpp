#include "botlab/messages/message_types.hpp"

#include <cstdio>
#include <map>

#include "botlab/messages/channels.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_firmware_status_t.hpp"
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
#include "mbot_lcm_msgs/exploration_status_t.hpp"
#include "mbot_lcm_msgs/mbot_analog_t.hpp"
#include "mbot_lcm_msgs/mbot_apriltag_array_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"
#include "mbot_lcm_msgs/mbot_motor_pwm_t.hpp"
#include "mbot_lcm_msgs/mbot_motor_vel_t.hpp"
#include "mbot_lcm_msgs/mbot_slam_reset_t.hpp"
#include "mbot_lcm_msgs/planner_request_t.hpp"
#include "mbot_lcm_msgs/slam_status_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"

namespace botlab {
namespace {

template <class T>
MessageType entry(std::string_view name, bool starts_with_utime) {
  return {name, static_cast<uint64_t>(T::getHash()), starts_with_utime,
          [](const std::vector<uint8_t>& data) { return decode_message<T>(data).has_value(); }};
}

const MessageType* find_by_name(std::string_view name) {
  for (const auto& t : known_message_types()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

}  // namespace

const std::vector<MessageType>& known_message_types() {
  static const std::vector<MessageType> types = {
      entry<lcmtypes::pose_xyt_t>("pose_xyt_t", true),
      entry<lcmtypes::odometry_t>("odometry_t", true),
      entry<lcmtypes::lidar_t>("lidar_t", true),
      entry<lcmtypes::mbot_encoder_t>("mbot_encoder_t", true),
      entry<lcmtypes::mbot_imu_t>("mbot_imu_t", true),
      entry<lcmtypes::mbot_motor_command_t>("mbot_motor_command_t", true),
      entry<lcmtypes::occupancy_grid_t>("occupancy_grid_t", true),
      entry<lcmtypes::particles_t>("particles_t", true),
      entry<lcmtypes::robot_path_t>("robot_path_t", true),
      entry<lcmtypes::exploration_status_t>("exploration_status_t", true),
      entry<lcmtypes::timestamp_t>("timestamp_t", true),
      entry<lcmtypes::reset_odometry_t>("reset_odometry_t", false),
      entry<lcmtypes::message_received_t>("message_received_t", true),
      entry<lcmtypes::mbot_firmware_status_t>("mbot_firmware_status_t", true),
      // The current MBot's types whose fingerprints no BotLab type shares (lcmtypes/mbot_lcm_msgs;
      // its pose2D_t, lidar_t, occupancy_grid_t, particles_t, path2D_t, timestamp_t and
      // mbot_message_received_t are BotLab's bytes and read as BotLab's types).
      entry<mbot_lcm_msgs::twist2D_t>("mbot_lcm_msgs.twist2D_t", true),
      entry<mbot_lcm_msgs::mbot_encoders_t>("mbot_lcm_msgs.mbot_encoders_t", true),
      entry<mbot_lcm_msgs::mbot_imu_t>("mbot_lcm_msgs.mbot_imu_t", true),
      entry<mbot_lcm_msgs::exploration_status_t>("mbot_lcm_msgs.exploration_status_t", true),
      entry<mbot_lcm_msgs::mbot_motor_pwm_t>("mbot_lcm_msgs.mbot_motor_pwm_t", true),
      entry<mbot_lcm_msgs::mbot_motor_vel_t>("mbot_lcm_msgs.mbot_motor_vel_t", true),
      entry<mbot_lcm_msgs::mbot_analog_t>("mbot_lcm_msgs.mbot_analog_t", true),
      entry<mbot_lcm_msgs::slam_status_t>("mbot_lcm_msgs.slam_status_t", true),
      entry<mbot_lcm_msgs::mbot_slam_reset_t>("mbot_lcm_msgs.mbot_slam_reset_t", true),
      entry<mbot_lcm_msgs::planner_request_t>("mbot_lcm_msgs.planner_request_t", true),
      entry<mbot_lcm_msgs::mbot_apriltag_array_t>("mbot_lcm_msgs.mbot_apriltag_array_t", true),
  };
  return types;
}

std::vector<const MessageType*> types_with_fingerprint(uint64_t fingerprint) {
  std::vector<const MessageType*> found;
  for (const auto& t : known_message_types()) {
    if (t.fingerprint == fingerprint) found.push_back(&t);
  }
  return found;
}

const MessageType* expected_type_for_channel(std::string_view channel) {
  static const std::map<std::string_view, std::string_view> expected = {
      {channels::kLidar, "lidar_t"},
      {channels::kOdometry, "odometry_t"},
      {channels::kEncoders, "mbot_encoder_t"},
      {channels::kImu, "mbot_imu_t"},
      {channels::kMotorCommand, "mbot_motor_command_t"},
      {channels::kTimesync, "timestamp_t"},
      {channels::kControllerPath, "robot_path_t"},
      {channels::kMessageConfirm, "message_received_t"},
      {channels::kPathReceived, "message_received_t"},
      {channels::kResetOdometry, "reset_odometry_t"},
      {channels::kTruePose, "pose_xyt_t"},
      {channels::kSlamPose, "pose_xyt_t"},
      {channels::kSlamMap, "occupancy_grid_t"},
      {channels::kSlamParticles, "particles_t"},
      {channels::kSlamHypotheses, "particles_t"},
      {channels::kExplorationStatus, "exploration_status_t"},
      {channels::kExplorationTour, "robot_path_t"},
      {channels::kFirmwareStatus, "mbot_firmware_status_t"},
  };
  const auto it = expected.find(channel);
  return it == expected.end() ? nullptr : find_by_name(it->second);
}

const MessageType* identify_type(uint64_t fingerprint, std::string_view channel) {
  const MessageType* expected = expected_type_for_channel(channel);
  if (expected && expected->fingerprint == fingerprint) return expected;
  const auto candidates = types_with_fingerprint(fingerprint);
  return candidates.empty() ? nullptr : candidates.front();
}

std::string hex_fingerprint(uint64_t fingerprint) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%016llx", static_cast<unsigned long long>(fingerprint));
  return buf;
}

std::string type_display_name(uint64_t fingerprint, std::string_view channel) {
  const MessageType* type = identify_type(fingerprint, channel);
  return type ? std::string(type->name) : "unknown " + hex_fingerprint(fingerprint);
}

std::optional<uint64_t> read_fingerprint(const std::vector<uint8_t>& data) {
  if (data.size() < 8) return std::nullopt;
  uint64_t fp = 0;
  for (int i = 0; i < 8; ++i) fp = (fp << 8) | data[static_cast<std::size_t>(i)];
  return fp;
}

std::optional<int64_t> read_message_utime(const std::vector<uint8_t>& data) {
  const auto fp = read_fingerprint(data);
  if (!fp || data.size() < 16) return std::nullopt;
  const auto candidates = types_with_fingerprint(*fp);
  if (candidates.empty() || !candidates.front()->starts_with_utime) return std::nullopt;
  uint64_t utime = 0;
  for (std::size_t i = 8; i < 16; ++i) utime = (utime << 8) | data[i];
  return static_cast<int64_t>(utime);
}

}  // namespace botlab
