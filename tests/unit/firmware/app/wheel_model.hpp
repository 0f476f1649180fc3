// A DC wheel for host tests: first-order speed response (time constant tau) towards the affine
// steady state of the calibration convention, zero inside the deadband, and an x4 encoder whose
// raw count has the drive config's polarity (so polarity-applied ticks match the wheel's travel).
#pragma once

#include <cmath>
#include <cstdint>

#include "mbot_core/encoder.h"

struct WheelModel {
  float slope = 0.95f;          // m/s per duty
  float deadband_duty = 0.07f;  // zero speed up to this |duty|
  float tau_s = 0.05f;
  float speed_mps = 0.0f;
  double travel_ticks = 0.0;  // polarity-applied
  mbot_encoder_params_t enc = mbot_encoder_default_params();

  float steady_speed(float duty) const {
    const float mag = std::fabs(duty);
    if (mag <= deadband_duty) return 0.0f;
    return std::copysign(slope * (mag - deadband_duty), duty);
  }

  void step(float duty, float dt_s) {
    speed_mps += (steady_speed(duty) - speed_mps) * (dt_s / (tau_s + dt_s));
    const double m_per_tick = 2.0 * M_PI * enc.wheel_radius_m / enc.ticks_per_rev;
    travel_ticks += speed_mps * dt_s / m_per_tick;
  }

  int32_t raw_ticks() const { return static_cast<int32_t>(std::llround(travel_ticks)) * enc.polarity; }
};
