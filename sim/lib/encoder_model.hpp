#pragma once
// Quadrature wheel encoder: counts whole ticks of wheel rotation. The count is
// floor(angle / (2 pi) * N) with N = gear ratio x counts per motor revolution, as an integer:
// it changes by one tick each time the wheel turns by 1/N of a revolution, in either direction,
// and never drifts from the travel it quantises.
#include <cstdint>

#include "mbot_core/params.h"

namespace botlab::sim {

struct EncoderOptions {
  int gear_ratio = MBOT_CLASSIC_GEAR_RATIO;                              // > 0
  int counts_per_motor_rev = MBOT_CLASSIC_ENCODER_COUNTS_PER_MOTOR_REV;  // > 0
  int64_t ticks_per_wheel_rev() const { return static_cast<int64_t>(gear_ratio) * counts_per_motor_rev; }

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

class WheelEncoder {
 public:
  explicit WheelEncoder(const EncoderOptions& options);

  // Adds wheel rotation [rad] (signed, positive driving forward).
  void advance(double angle_rad);
  int64_t ticks() const { return ticks_; }
  double angle_rad() const { return angle_rad_; }

 private:
  double ticks_per_rad_;
  double angle_rad_ = 0.0;
  int64_t ticks_ = 0;
};

}  // namespace botlab::sim
