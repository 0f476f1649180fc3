#include "sim/lib/slip_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
bool fraction(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

void SlipOptions::check() const {
  const SlipOptions& o = *this;
  require(fraction(o.left_fraction) && o.left_fraction < 1.0, "slip options: left slip fraction must be in [0, 1)");
  require(fraction(o.right_fraction) && o.right_fraction < 1.0, "slip options: right slip fraction must be in [0, 1)");
  for (const SlipEvent& e : o.events) {
    require(std::isfinite(e.start_s) && e.start_s >= 0.0, "slip event: start must be >= 0 [s]");
    require(positive(e.duration_s), "slip event: duration must be > 0 [s]");
    require(fraction(e.left_fraction) && fraction(e.right_fraction), "slip event: slip fractions must be in [0, 1]");
  }
  require(non_negative(o.noise_std) && o.noise_std <= 1.0, "slip options: slip noise std must be in [0, 1]");
  require(non_negative(o.noise_std_per_mps2) && o.noise_std_per_mps2 <= 1.0,
          "slip options: slip noise std per m/s^2 must be in [0, 1]");
  require(non_negative(o.noise_std_per_radps) && o.noise_std_per_radps <= 1.0,
          "slip options: slip noise std per rad/s must be in [0, 1]");
  require(positive(o.noise_correlation_s) && o.noise_correlation_s <= 1e6,
          "slip options: slip noise correlation time must be in (0, 1e6] s");
}

WheelSlip scripted_slip_at(const SlipOptions& o, TimestampUs t_us) {
  WheelSlip s{o.left_fraction, o.right_fraction};
  const double t_s = us_to_seconds(t_us);
  for (const SlipEvent& e : o.events) {
    if (t_s >= e.start_s && t_s < e.start_s + e.duration_s) {
      s.left += e.left_fraction;
      s.right += e.right_fraction;
    }
  }
  s.left = std::min(s.left, 1.0);
  s.right = std::min(s.right, 1.0);
  return s;
}

SlipModel::SlipModel(const SlipOptions& options, uint64_t seed)
    : options_((options.check(), options)), left_noise_(seed, "left_slip"), right_noise_(seed, "right_slip") {
  if (options_.has_noise()) {
    // Start in the stationary distribution, so the first seconds are like any others.
    left_state_ = left_noise_.gaussian(1.0);
    right_state_ = right_noise_.gaussian(1.0);
  }
}

double SlipModel::random_part(Rng& noise, double& state, double keep, double std) {
  state = state * keep + std::sqrt(1.0 - keep * keep) * noise.gaussian(1.0);
  return state * std;
}

void SlipModel::set_dt(double dt_s) {
  if (dt_s == last_dt_s_) return;
  last_dt_s_ = dt_s;
  keep_ = std::exp(-dt_s / options_.noise_correlation_s);
  demand_gain_ = 1.0 - std::exp(-dt_s / kSlipDemandTimeConstantS);
}

WheelSlip SlipModel::step(TimestampUs t_us, double dt_s, double left_accel_mps2, double right_accel_mps2,
                          double turn_rate_radps) {
  WheelSlip s = scripted_slip_at(options_, t_us);
  if (options_.has_noise()) {
    set_dt(dt_s);
    const auto lowpass = [this](double& state, double input) {
      if (std::isfinite(input)) state += (input - state) * demand_gain_;
    };
    lowpass(left_accel_mps2_, left_accel_mps2);
    lowpass(right_accel_mps2_, right_accel_mps2);
    lowpass(turn_rate_radps_, turn_rate_radps);
    const double turn_std = options_.noise_std_per_radps * std::abs(turn_rate_radps_);
    const auto wheel_std = [&](double accel_mps2) {
      return options_.noise_std + options_.noise_std_per_mps2 * std::abs(accel_mps2) + turn_std;
    };
    s.left += random_part(left_noise_, left_state_, keep_, wheel_std(left_accel_mps2_));
    s.right += random_part(right_noise_, right_state_, keep_, wheel_std(right_accel_mps2_));
  }
  s.left = std::clamp(s.left, -1.0, 1.0);
  s.right = std::clamp(s.right, -1.0, 1.0);
  return s;
}

}  // namespace botlab::sim
