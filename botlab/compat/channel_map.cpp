#include "botlab/compat/channel_map.hpp"

#include "botlab/compat/mbot_channels.hpp"
#include "botlab/messages/channels.hpp"

namespace botlab::compat {

const std::vector<ChannelPair>& channel_pairs() {
  namespace b = botlab::channels;
  namespace m = botlab::mbot_channels;
  static const std::vector<ChannelPair> pairs = {
      {m::kOdometry, "pose2D_t", b::kOdometry, "odometry_t", Correspondence::kRenamed, ""},
      {m::kVelocityCommand, "twist2D_t", b::kMotorCommand, "mbot_motor_command_t", Correspondence::kTranslated,
       "vy dropped (differential drive); non-finite commands refused"},
      {m::kEncoders, "mbot_encoders_t", b::kEncoders, "mbot_encoder_t", Correspondence::kTranslated,
       "3 raw motor slots <-> left/right forward-positive; polarity and slots from the options"},
      {m::kImu, "mbot_imu_t", b::kImu, "mbot_imu_t", Correspondence::kTranslated,
       "gyro rad/s <-> deg/s; quaternion <-> Tait-Bryan angles"},
      {"EXPLORATION_STATUS", "exploration_status_t", b::kExplorationStatus, "exploration_status_t",
       Correspondence::kTranslated, "team_number added / dropped; states by meaning"},
      {m::kOdometryReset, "pose2D_t", b::kResetOdometry, "reset_odometry_t", Correspondence::kTranslated,
       "utime dropped / set to the receive time"},
      {m::kTimesync, "timestamp_t", b::kTimesync, "timestamp_t", Correspondence::kShared, ""},
      {"SLAM_POSE", "pose2D_t", b::kSlamPose, "pose_xyt_t", Correspondence::kShared, ""},
      {"SLAM_MAP", "occupancy_grid_t", b::kSlamMap, "occupancy_grid_t", Correspondence::kShared, ""},
      {"SLAM_PARTICLES", "particles_t", b::kSlamParticles, "particles_t", Correspondence::kShared, ""},
      {"CONTROLLER_PATH", "path2D_t", b::kControllerPath, "robot_path_t", Correspondence::kShared, ""},
      {"MSG_CONFIRM", "mbot_message_received_t", b::kMessageConfirm, "message_received_t", Correspondence::kShared, ""},
      {"LIDAR", "lidar_t", b::kLidar, "lidar_t", Correspondence::kShared,
       "same bytes, mirrored angles: the current driver's thetas are counter-clockwise, BotLab's "
       "clockwise, and nothing in a message says which; read a current MBot's scans with "
       "--lidar-convention counterclockwise (slam, botgui)"},
  };
  return pairs;
}

const char* to_string(Correspondence c) {
  switch (c) {
    case Correspondence::kTranslated: return "translated";
    case Correspondence::kRenamed: return "renamed";
    case Correspondence::kShared: return "shared";
  }
  return "?";
}

}  // namespace botlab::compat
