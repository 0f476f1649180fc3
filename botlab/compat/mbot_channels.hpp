#pragma once
// Channel names of the current (Pico-era) MBot stack, mbot_lcm_msgs' channels (the serial
// server's lcm_config.h; ../shared/data/mbot_lcm_msgs/README.md). BotLab's own names live in
// botlab/messages/channels.hpp; where the two stacks use one name it is listed there only.
namespace botlab::mbot_channels {

inline constexpr char kTimesync[] = "MBOT_TIMESYNC";                   // timestamp_t (serial topic 201)
inline constexpr char kOdometry[] = "MBOT_ODOMETRY";                   // pose2D_t (210)
inline constexpr char kOdometryReset[] = "MBOT_ODOMETRY_RESET";        // pose2D_t (211)
inline constexpr char kVelocityCommand[] = "MBOT_VEL_CMD";             // twist2D_t (214)
inline constexpr char kImu[] = "MBOT_IMU";                             // mbot_imu_t (220)
inline constexpr char kEncoders[] = "MBOT_ENCODERS";                   // mbot_encoders_t (221)
inline constexpr char kEncodersReset[] = "MBOT_ENCODERS_RESET";        // mbot_encoders_t (222)
inline constexpr char kAnalogIn[] = "MBOT_ANALOG_IN";                  // mbot_analog_t (223)
inline constexpr char kMotorPwmCommand[] = "MBOT_MOTOR_PWM_CMD";       // mbot_motor_pwm_t (230)
inline constexpr char kMotorVelocityCommand[] = "MBOT_MOTOR_VEL_CMD";  // mbot_motor_vel_t (231)
inline constexpr char kMotorVelocity[] = "MBOT_MOTOR_VEL";             // mbot_motor_vel_t (232)
inline constexpr char kMotorPwm[] = "MBOT_MOTOR_PWM";                  // mbot_motor_pwm_t (233)
inline constexpr char kVelocity[] = "MBOT_VEL";                        // twist2D_t (234)
inline constexpr char kApriltags[] = "MBOT_APRILTAG_ARRAY";            // mbot_apriltag_array_t (235)
inline constexpr char kSlamStatus[] = "SLAM_STATUS";                   // slam_status_t
inline constexpr char kPathRequest[] = "PATH_REQUEST";                 // planner_request_t

}  // namespace botlab::mbot_channels
