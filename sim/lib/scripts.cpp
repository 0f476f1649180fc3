#include "sim/lib/scripts.hpp"

#include <cmath>
#include <stdexcept>

#include "botlab/common/pose2.hpp"

namespace botlab::sim {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

// Appends commands (v, w) every 1/rate_hz from *t_us for duration_s; advances *t_us.
void hold(std::vector<MotorCommand>& out, TimestampUs* t_us, double duration_s, double rate_hz, double v, double w) {
  const TimestampUs end_us = *t_us + seconds_to_us(duration_s);
  const double period_us = 1e6 / rate_hz;
  const TimestampUs start_us = *t_us;
  for (int64_t k = 0;; ++k) {
    const TimestampUs t = start_us + static_cast<TimestampUs>(std::llround(k * period_us));
    if (t >= end_us) break;
    out.push_back(MotorCommand::body_velocity(t, v, w));
  }
  *t_us = end_us;
}

}  // namespace

std::vector<MotorCommand> square_script(const SquareScriptOptions& o) {
  if (!positive(o.side_m) || !positive(o.speed_mps) || !positive(o.turn_rate_radps) || o.laps <= 0 ||
      !positive(o.rate_hz)) {
    throw std::invalid_argument("square script: side, speed, turn rate, laps and rate must be > 0");
  }
  std::vector<MotorCommand> out;
  TimestampUs t = 0;
  const double w = o.counter_clockwise ? o.turn_rate_radps : -o.turn_rate_radps;
  for (int lap = 0; lap < o.laps; ++lap) {
    for (int side = 0; side < 4; ++side) {
      hold(out, &t, o.side_m / o.speed_mps, o.rate_hz, o.speed_mps, 0.0);
      hold(out, &t, 0.5 * kPi / o.turn_rate_radps, o.rate_hz, 0.0, w);
    }
  }
  out.push_back(MotorCommand::body_velocity(t, 0.0, 0.0));
  return out;
}

std::vector<MotorCommand> constant_script(double trans_v_mps, double angular_v_radps, double duration_s,
                                          double rate_hz) {
  if (!positive(duration_s) || !positive(rate_hz)) {
    throw std::invalid_argument("constant script: duration and rate must be > 0");
  }
  std::vector<MotorCommand> out;
  TimestampUs t = 0;
  hold(out, &t, duration_s, rate_hz, trans_v_mps, angular_v_radps);
  out.push_back(MotorCommand::body_velocity(t, 0.0, 0.0));
  return out;
}

}  // namespace botlab::sim
