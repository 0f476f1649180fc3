#pragma once
// The one registry of LCM channel names, BotLab's names. Every program takes its channel
// names from here (and may let the user override them on the command line).
namespace botlab::channels {

inline constexpr char kLidar[] = "LIDAR";                           // lidar_t
inline constexpr char kOdometry[] = "ODOMETRY";                     // odometry_t
inline constexpr char kEncoders[] = "MBOT_ENCODERS";                // mbot_encoder_t
inline constexpr char kImu[] = "MBOT_IMU";                          // mbot_imu_t
inline constexpr char kMotorCommand[] = "MBOT_MOTOR_COMMAND";       // mbot_motor_command_t
inline constexpr char kTimesync[] = "MBOT_TIMESYNC";                // timestamp_t
inline constexpr char kControllerPath[] = "CONTROLLER_PATH";        // robot_path_t
inline constexpr char kMessageConfirm[] = "MSG_CONFIRM";            // message_received_t
inline constexpr char kPathReceived[] = "PATH_RECIEVED";            // message_received_t (sic, 2017 logs)
inline constexpr char kResetOdometry[] = "RESET_ODOMETRY";          // reset_odometry_t
inline constexpr char kTruePose[] = "TRUE_POSE";                    // pose_xyt_t
inline constexpr char kSlamPose[] = "SLAM_POSE";                    // pose_xyt_t
inline constexpr char kSlamMap[] = "SLAM_MAP";                      // occupancy_grid_t
inline constexpr char kSlamParticles[] = "SLAM_PARTICLES";          // particles_t
inline constexpr char kExplorationStatus[] = "EXPLORATION_STATUS";  // exploration_status_t
inline constexpr char kExplorationTour[] =
    "EXPLORATION_TOUR";                                   // robot_path_t: frontier targets in tour order, then home
inline constexpr char kFirmwareStatus[] = "MBOT_STATUS";  // mbot_firmware_status_t

// particles_t: global localization's hypotheses (the modes: pose, weight) while unsure.
inline constexpr char kSlamHypotheses[] = "SLAM_HYPOTHESES";

}  // namespace botlab::channels
