#pragma once
// Unit and range conventions of BotLab's message fields, for every producer of those messages
// (the simulator, the serial bridge) to share.
#include <algorithm>
#include <cstdint>
#include <limits>

namespace botlab {

// mbot_imu_t.gyro is in deg/s (librobotcontrol's convention, as in the real BotLab logs).
inline constexpr double kDegreesPerRadian = 57.29577951308232;

// mbot_encoder_t's int16 per-message deltas: larger counts saturate instead of wrapping.
inline int16_t saturate_int16(int64_t value) {
  return static_cast<int16_t>(
      std::clamp<int64_t>(value, std::numeric_limits<int16_t>::min(), std::numeric_limits<int16_t>::max()));
}

}  // namespace botlab
