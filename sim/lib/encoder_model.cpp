#include "sim/lib/encoder_model.hpp"

#include <cmath>
#include <stdexcept>

#include "botlab/common/pose2.hpp"

namespace botlab::sim {

void EncoderOptions::check() const {
  const EncoderOptions& o = *this;
  if (o.gear_ratio <= 0) throw std::invalid_argument("EncoderOptions: gear_ratio must be > 0");
  if (o.counts_per_motor_rev <= 0) {
    throw std::invalid_argument("EncoderOptions: counts_per_motor_rev must be > 0");
  }
}

WheelEncoder::WheelEncoder(const EncoderOptions& options)
    : ticks_per_rad_((options.check(), static_cast<double>(options.ticks_per_wheel_rev())) / (2.0 * kPi)) {}

void WheelEncoder::advance(double angle_rad) {
  angle_rad_ += angle_rad;
  ticks_ = static_cast<int64_t>(std::floor(angle_rad_ * ticks_per_rad_));
}

}  // namespace botlab::sim
