#include "botlab/compat/translation.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>

#include "botlab/messages/message_units.hpp"

namespace botlab::compat {
namespace {

void add_note(std::string& notes, const std::string& note) {
  if (!notes.empty()) notes += "; ";
  notes += note;
}

int32_t saturate_int32(int64_t value) {
  if (value > std::numeric_limits<int32_t>::max()) return std::numeric_limits<int32_t>::max();
  if (value < std::numeric_limits<int32_t>::min()) return std::numeric_limits<int32_t>::min();
  return static_cast<int32_t>(value);
}

// A BotLab wheel count (forward positive) from a slot's raw count, and back: the sign is
// polarity for the left wheel and -polarity for the (mirrored) right wheel.
int64_t wheel_sign(const CompatOptions& o, bool left) {
  return left ? o.encoder_polarity[o.left_motor_slot] : -o.encoder_polarity[o.right_motor_slot];
}

bool all_finite(std::initializer_list<float> values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

void CompatOptions::check() const {
  if (left_motor_slot < 0 || left_motor_slot > 2) throw std::invalid_argument("left_motor_slot must be 0, 1 or 2");
  if (right_motor_slot < 0 || right_motor_slot > 2) throw std::invalid_argument("right_motor_slot must be 0, 1 or 2");
  if (left_motor_slot == right_motor_slot)
    throw std::invalid_argument("left_motor_slot and right_motor_slot must differ");
  for (int p : encoder_polarity) {
    if (p != 1 && p != -1) throw std::invalid_argument("encoder_polarity values must be 1 or -1");
  }
  if (!(quaternion_norm_tolerance > 0.0 && quaternion_norm_tolerance < 1.0))
    throw std::invalid_argument("quaternion_norm_tolerance must be in (0, 1)");
}

float gyro_dps_from_radps(float radps) { return static_cast<float>(static_cast<double>(radps) * kDegreesPerRadian); }
float gyro_radps_from_dps(float dps) { return static_cast<float>(static_cast<double>(dps) / kDegreesPerRadian); }

std::array<float, 4> quaternion_from_rpy(const std::array<float, 3>& rpy_rad) {
  const double cr = std::cos(0.5 * rpy_rad[0]), sr = std::sin(0.5 * rpy_rad[0]);
  const double cp = std::cos(0.5 * rpy_rad[1]), sp = std::sin(0.5 * rpy_rad[1]);
  const double cy = std::cos(0.5 * rpy_rad[2]), sy = std::sin(0.5 * rpy_rad[2]);
  double w = cr * cp * cy + sr * sp * sy;
  double x = sr * cp * cy - cr * sp * sy;
  double y = cr * sp * cy + sr * cp * sy;
  double z = cr * cp * sy - sr * sp * cy;
  if (w < 0) {  // q and -q are one rotation: give the one with w >= 0
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  return {static_cast<float>(w), static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

std::array<float, 3> rpy_from_quaternion(const std::array<float, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double sin_pitch = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);  // rounding can leave [-1, 1]
  const double pitch = std::asin(sin_pitch);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {static_cast<float>(roll), static_cast<float>(pitch), static_cast<float>(yaw)};
}

Translated<BotlabEncoders> encoders_to_botlab(const MbotEncoders& in, const CompatOptions& o) {
  Translated<BotlabEncoders> out;
  BotlabEncoders m;
  m.utime = in.utime;
  m.left_ticks = wheel_sign(o, true) * in.ticks[o.left_motor_slot];
  m.right_ticks = wheel_sign(o, false) * in.ticks[o.right_motor_slot];
  const int64_t left_delta = wheel_sign(o, true) * in.delta_ticks[o.left_motor_slot];
  const int64_t right_delta = wheel_sign(o, false) * in.delta_ticks[o.right_motor_slot];
  m.left_delta = saturate_int16(left_delta);
  m.right_delta = saturate_int16(right_delta);
  if (m.left_delta != left_delta || m.right_delta != right_delta) add_note(out.note, "a delta beyond int16 saturated");
  out.message = m;
  return out;
}

int32_t DeltaTimeTracker::next(TimestampUs utime, std::string* note) {
  int32_t delta = 0;
  if (!previous_utime_) {
    if (note) add_note(*note, "first message: delta_time 0 (unknown)");
  } else if (utime <= *previous_utime_) {
    if (note) add_note(*note, "utime did not advance: delta_time 0");
  } else {
    const int64_t gap = utime - *previous_utime_;
    delta = saturate_int32(gap);
    if (delta != gap && note) add_note(*note, "delta_time beyond int32 saturated");
  }
  previous_utime_ = utime;
  return delta;
}

Translated<MbotEncoders> encoders_to_mbot(const BotlabEncoders& in, const CompatOptions& o,
                                          DeltaTimeTracker& delta_time) {
  Translated<MbotEncoders> out;
  MbotEncoders m;
  m.utime = in.utime;
  // The sign is its own inverse.
  m.ticks[o.left_motor_slot] = wheel_sign(o, true) * in.left_ticks;
  m.ticks[o.right_motor_slot] = wheel_sign(o, false) * in.right_ticks;
  m.delta_ticks[o.left_motor_slot] = static_cast<int32_t>(wheel_sign(o, true) * in.left_delta);
  m.delta_ticks[o.right_motor_slot] = static_cast<int32_t>(wheel_sign(o, false) * in.right_delta);
  m.delta_time_us = delta_time.next(in.utime, &out.note);
  out.message = m;
  return out;
}

Translated<BotlabImu> imu_to_botlab(const MbotImu& in, const CompatOptions& o) {
  Translated<BotlabImu> out;
  BotlabImu m;
  m.utime = in.utime;
  for (int i = 0; i < 3; ++i) m.gyro_dps[i] = gyro_dps_from_radps(in.gyro_radps[i]);
  m.accel_mps2 = in.accel_mps2;
  m.mag_ut = in.mag_ut;
  m.temp_c = in.temp_c;
  const auto& q = in.quaternion_wxyz;
  const double norm = std::sqrt(double{q[0]} * q[0] + double{q[1]} * q[1] + double{q[2]} * q[2] + double{q[3]} * q[3]);
  const bool unit_quaternion = std::isfinite(norm) && std::abs(norm - 1.0) <= o.quaternion_norm_tolerance;
  bool from_quaternion = false;
  switch (o.imu_angles) {
    case ImuAnglesSource::kAuto: from_quaternion = unit_quaternion; break;
    case ImuAnglesSource::kQuaternion: from_quaternion = true; break;
    case ImuAnglesSource::kRpy: from_quaternion = false; break;
  }
  if (from_quaternion && norm > 0.0) {
    m.tait_bryan_rad = rpy_from_quaternion({static_cast<float>(q[0] / norm), static_cast<float>(q[1] / norm),
                                            static_cast<float>(q[2] / norm), static_cast<float>(q[3] / norm)});
  } else if (from_quaternion) {
    m.tait_bryan_rad = {0.0f, 0.0f, 0.0f};
    add_note(out.note, "zero quaternion: angles 0");
  } else {
    m.tait_bryan_rad = in.angles_rpy_rad;
  }
  out.message = m;
  return out;
}

Translated<MbotImu> imu_to_mbot(const BotlabImu& in) {
  Translated<MbotImu> out;
  MbotImu m;
  m.utime = in.utime;
  for (int i = 0; i < 3; ++i) m.gyro_radps[i] = gyro_radps_from_dps(in.gyro_dps[i]);
  m.accel_mps2 = in.accel_mps2;
  m.mag_ut = in.mag_ut;
  m.temp_c = in.temp_c;
  m.angles_rpy_rad = in.tait_bryan_rad;
  m.quaternion_wxyz = quaternion_from_rpy(in.tait_bryan_rad);
  out.message = m;
  return out;
}

Translated<BotlabMotorCommand> velocity_to_botlab(const MbotTwist2D& in) {
  Translated<BotlabMotorCommand> out;
  if (!all_finite({in.vx_mps, in.vy_mps, in.wz_radps})) {
    out.note = "refused: a velocity is not finite";
    return out;
  }
  if (in.vy_mps != 0.0f) out.note = "vy " + std::to_string(in.vy_mps) + " m/s dropped (differential drive)";
  out.message = BotlabMotorCommand{in.utime, in.vx_mps, in.wz_radps};
  return out;
}

Translated<MbotTwist2D> velocity_to_mbot(const BotlabMotorCommand& in) {
  Translated<MbotTwist2D> out;
  if (!all_finite({in.trans_v_mps, in.angular_v_radps})) {
    out.note = "refused: a velocity is not finite";
    return out;
  }
  out.message = MbotTwist2D{in.utime, in.trans_v_mps, 0.0f, in.angular_v_radps};
  return out;
}

const ExplorationNumbering kBotlabExplorationNumbering{{0, 1, 2, 3, 4}, {0, 1, 2}};
const ExplorationNumbering kMbotExplorationNumbering{{0, 1, 2, 3, 4}, {0, 1, 2}};

std::optional<ExplorationState> exploration_state_of(int8_t code, const ExplorationNumbering& n) {
  for (std::size_t i = 0; i < n.state_codes.size(); ++i) {
    if (n.state_codes[i] == code) return static_cast<ExplorationState>(i);
  }
  return std::nullopt;
}

std::optional<ExplorationProgress> exploration_progress_of(int8_t code, const ExplorationNumbering& n) {
  for (std::size_t i = 0; i < n.progress_codes.size(); ++i) {
    if (n.progress_codes[i] == code) return static_cast<ExplorationProgress>(i);
  }
  return std::nullopt;
}

namespace {

// Re-numbers one status message from one set's codes to the other's; nullopt (reason in *why)
// for a code the source set does not define.
std::optional<std::pair<int8_t, int8_t>> renumber(int8_t state, int8_t status, const ExplorationNumbering& from,
                                                  const ExplorationNumbering& to, std::string* why) {
  const auto s = exploration_state_of(state, from);
  if (!s) {
    *why = "refused: state " + std::to_string(state) + " is not a STATE_* code";
    return std::nullopt;
  }
  const auto p = exploration_progress_of(status, from);
  if (!p) {
    *why = "refused: status " + std::to_string(status) + " is not a STATUS_* code";
    return std::nullopt;
  }
  return std::make_pair(to.state_codes[static_cast<std::size_t>(*s)], to.progress_codes[static_cast<std::size_t>(*p)]);
}

}  // namespace

Translated<BotlabExplorationStatus> exploration_to_botlab(const MbotExplorationStatus& in, const CompatOptions& o) {
  Translated<BotlabExplorationStatus> out;
  const auto codes = renumber(in.state, in.status, kMbotExplorationNumbering, kBotlabExplorationNumbering, &out.note);
  if (codes) out.message = BotlabExplorationStatus{in.utime, o.team_number, codes->first, codes->second};
  return out;
}

Translated<MbotExplorationStatus> exploration_to_mbot(const BotlabExplorationStatus& in) {
  Translated<MbotExplorationStatus> out;
  const auto codes = renumber(in.state, in.status, kBotlabExplorationNumbering, kMbotExplorationNumbering, &out.note);
  if (codes) out.message = MbotExplorationStatus{in.utime, codes->first, codes->second};
  return out;
}

Translated<BotlabOdometryReset> odometry_reset_to_botlab(const MbotPose2D& in) {
  Translated<BotlabOdometryReset> out;
  if (!all_finite({in.x_m, in.y_m, in.theta_rad})) {
    out.note = "refused: a coordinate is not finite";
    return out;
  }
  out.message = BotlabOdometryReset{in.x_m, in.y_m, in.theta_rad};
  return out;
}

Translated<MbotPose2D> odometry_reset_to_mbot(const BotlabOdometryReset& in, TimestampUs utime) {
  Translated<MbotPose2D> out;
  if (!all_finite({in.x_m, in.y_m, in.theta_rad})) {
    out.note = "refused: a coordinate is not finite";
    return out;
  }
  out.message = MbotPose2D{utime, in.x_m, in.y_m, in.theta_rad};
  return out;
}

}  // namespace botlab::compat
