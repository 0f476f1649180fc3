#pragma once
// Translation between BotLab's 2017 messages and the current MBot's (messages.hpp), both ways,
// with every unit and convention conversion done here and only here (README.md gives each rule
// and where it was read in the firmware). Pure functions of the message and the options, except
// the encoders' delta_time, which needs the previous message's time (DeltaTimeTracker).
#include <array>
#include <optional>
#include <string>

#include "botlab/compat/messages.hpp"

namespace botlab::compat {

// Where BotLab's tait_bryan angles come from when translating the current IMU message.
enum class ImuAnglesSource {
  kAuto,        // the quaternion when it is a unit quaternion, else angles_rpy (the stock Classic
                // firmware fills angles_rpy only with the magnetometer on, which it is not)
  kQuaternion,  // always the quaternion (a zero quaternion gives zero angles)
  kRpy,         // always angles_rpy
};

struct CompatOptions {
  // Control-board motor slots of the left and right wheels (MBot Classic firmware: MOT_L 0,
  // MOT_R 1, slot 2 unused).
  int left_motor_slot = 0;
  int right_motor_slot = 1;
  // The robot's encoder polarity per slot, +1 or -1, as its firmware prints it at boot
  // ("Encoder Polarity: a b c", from the calibration in FRAM). The stock firmware leaves
  // MBOT_ENCODERS raw; BotLab's counts are positive for forward wheel rotation.
  std::array<int, 3> encoder_polarity{1, 1, 1};
  ImuAnglesSource imu_angles = ImuAnglesSource::kAuto;
  // A quaternion is taken as an orientation when |norm - 1| is within this (kAuto).
  double quaternion_norm_tolerance = 0.05;
  // exploration_status_t.team_number given to translated BotLab status messages.
  int32_t team_number = 0;

  // Throws std::invalid_argument naming the field: slots outside 0..2 or equal, a polarity not
  // +1 / -1, a tolerance outside (0, 1).
  void check() const;
};

// A translation: the message, or nullopt when it cannot be translated faithfully; `note` says
// what was lost (message present) or why it was refused (message absent); "" when exact.
template <class T>
struct Translated {
  std::optional<T> message;
  std::string note;
  bool ok() const { return message.has_value(); }
};

// ---- units, each conversion once ----
// (the factor is botlab/messages/message_units.hpp's kDegreesPerRadian, BotLab's deg/s rule)
float gyro_dps_from_radps(float radps);
float gyro_radps_from_dps(float dps);

// Orientation as roll (x), pitch (y), yaw (z) Tait-Bryan angles, applied yaw then pitch then roll
// (z-y'-x''), and as a unit quaternion w, x, y, z: the convention of the firmware's own
// quaternion-to-angles code. quaternion_from_rpy gives w >= 0.
std::array<float, 4> quaternion_from_rpy(const std::array<float, 3>& rpy_rad);
std::array<float, 3> rpy_from_quaternion(const std::array<float, 4>& wxyz);

// ---- MBOT_ENCODERS ----
// Current -> BotLab: left = polarity[left slot] * ticks[left slot], right = -polarity[right slot]
// * ticks[right slot] (the firmware's body velocity is vx = r (w_left - w_right) / 2 on
// polarity-corrected wheel speeds: the right wheel is mounted mirrored). Deltas beyond int16
// saturate (noted); delta_time and the unused slot are dropped.
Translated<BotlabEncoders> encoders_to_botlab(const MbotEncoders& in, const CompatOptions& options);

// delta_time for BotLab -> current: the time since the previous message on the channel. The
// first message, and one whose utime does not advance, gets 0 (noted); a gap beyond int32
// saturates (noted).
class DeltaTimeTracker {
 public:
  int32_t next(TimestampUs utime, std::string* note);

 private:
  std::optional<TimestampUs> previous_utime_;
};

// BotLab -> current: the inverse mapping of encoders_to_botlab, the unused slot 0.
Translated<MbotEncoders> encoders_to_mbot(const BotlabEncoders& in, const CompatOptions& options,
                                          DeltaTimeTracker& delta_time);

// ---- MBOT_IMU ----
// Current -> BotLab: gyro rad/s -> deg/s; accel, mag, temp as they are; angles per
// options.imu_angles; the quaternion itself is dropped.
Translated<BotlabImu> imu_to_botlab(const MbotImu& in, const CompatOptions& options);
// BotLab -> current: gyro deg/s -> rad/s; angles_rpy = tait_bryan; the quaternion made from them.
Translated<MbotImu> imu_to_mbot(const BotlabImu& in);

// ---- MBOT_VEL_CMD <-> MBOT_MOTOR_COMMAND (same units) ----
// Refused when a value is not finite (a motor command must never carry NaN). vy, which a
// differential drive cannot follow, is dropped and noted when not 0.
Translated<BotlabMotorCommand> velocity_to_botlab(const MbotTwist2D& in);
Translated<MbotTwist2D> velocity_to_mbot(const BotlabMotorCommand& in);

// ---- EXPLORATION_STATUS ----
// States and statuses go through their meaning (ExplorationState), each set's numbering in its
// own table; a code the source set does not define is refused, naming it.
enum class ExplorationState { kInitializing, kExploringMap, kReturningHome, kCompleted, kFailed };
enum class ExplorationProgress { kInProgress, kComplete, kFailed };
struct ExplorationNumbering {
  std::array<int8_t, 5> state_codes;     // by ExplorationState
  std::array<int8_t, 3> progress_codes;  // by ExplorationProgress
};
// BotLab's lcmtypes/exploration_status_t.lcm and mbot_lcm_msgs' exploration_status_t.lcm. The
// two agree today (README.md); they are kept apart so that a change in one is one table edit.
extern const ExplorationNumbering kBotlabExplorationNumbering;
extern const ExplorationNumbering kMbotExplorationNumbering;
std::optional<ExplorationState> exploration_state_of(int8_t code, const ExplorationNumbering& numbering);
std::optional<ExplorationProgress> exploration_progress_of(int8_t code, const ExplorationNumbering& numbering);

Translated<BotlabExplorationStatus> exploration_to_botlab(const MbotExplorationStatus& in,
                                                          const CompatOptions& options);
Translated<MbotExplorationStatus> exploration_to_mbot(const BotlabExplorationStatus& in);  // team_number dropped

// ---- MBOT_ODOMETRY_RESET <-> RESET_ODOMETRY ----
Translated<BotlabOdometryReset> odometry_reset_to_botlab(const MbotPose2D& in);  // utime dropped
// BotLab's reset carries no time: it is stamped with `utime` (the time it was received).
Translated<MbotPose2D> odometry_reset_to_mbot(const BotlabOdometryReset& in, TimestampUs utime);

}  // namespace botlab::compat
