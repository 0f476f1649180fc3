#include "botlab/control/velocity_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace botlab {

void VelocityLimits::check() const {
  const std::pair<const char*, double> fields[] = {{"max_v_mps", max_v_mps},
                                                   {"max_w_radps", max_w_radps},
                                                   {"max_accel_mps2", max_accel_mps2},
                                                   {"max_angular_accel_radps2", max_angular_accel_radps2}};
  for (const auto& [name, value] : fields) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("VelocityLimits: ") + name + " must be positive and finite");
    }
  }
}

VelocityLimiter::VelocityLimiter(VelocityLimits limits) : limits_(limits) { limits_.check(); }

VelocityCommand VelocityLimiter::apply(VelocityCommand desired, double dt_s) {
  if (!std::isfinite(desired.v_mps) || !std::isfinite(desired.w_radps) || !(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return last_;
  }
  const double v = std::clamp(desired.v_mps, -limits_.max_v_mps, limits_.max_v_mps);
  const double w = std::clamp(desired.w_radps, -limits_.max_w_radps, limits_.max_w_radps);
  const double dv = limits_.max_accel_mps2 * dt_s;
  const double dw = limits_.max_angular_accel_radps2 * dt_s;
  last_.v_mps = std::clamp(v, last_.v_mps - dv, last_.v_mps + dv);
  last_.w_radps = std::clamp(w, last_.w_radps - dw, last_.w_radps + dw);
  return last_;
}

}  // namespace botlab
