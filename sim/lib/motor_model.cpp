#include "sim/lib/motor_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("motor options: " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

void check_fit(const WheelMotorFit& f, const std::string& wheel) {
  require(positive(f.forward_slope_mps_per_duty), wheel + " forward slope must be > 0");
  require(std::isfinite(f.forward_intercept_mps) && f.forward_intercept_mps <= 0.0,
          wheel + " forward intercept must be <= 0 [m/s]");
  require(positive(f.backward_slope_mps_per_duty), wheel + " backward slope must be > 0");
  require(std::isfinite(f.backward_intercept_mps) && f.backward_intercept_mps >= 0.0,
          wheel + " backward intercept must be >= 0 [m/s]");
}

}  // namespace

void MotorOptions::check() const {
  const MotorOptions& o = *this;
  check_fit(o.left, "left");
  check_fit(o.right, "right");
  require(positive(o.time_constant_s), "time constant must be > 0 [s]");
  require(std::isfinite(o.noise_fraction) && o.noise_fraction >= 0.0, "noise fraction must be >= 0");
  require(positive(o.battery_voltage_v), "battery voltage must be > 0 [V]");
  require(positive(o.nominal_voltage_v), "nominal voltage must be > 0 [V]");
  require(positive(o.fit_wheel_radius_m), "fit wheel radius must be > 0 [m]");
}

WheelMotor::WheelMotor(const WheelMotorFit& fit, const MotorOptions& options, Rng noise)
    : fit_(fit),
      time_constant_s_(options.time_constant_s),
      noise_fraction_(options.noise_fraction),
      voltage_ratio_(options.battery_voltage_v / options.nominal_voltage_v),
      fit_wheel_radius_m_(options.fit_wheel_radius_m),
      noise_(noise) {
  options.check();
}

double WheelMotor::steady_state_speed_mps(double duty) const {
  if (!std::isfinite(duty)) return 0.0;
  const double d = std::clamp(duty, -1.0, 1.0) * voltage_ratio_;
  if (d > 0.0) return std::max(0.0, fit_.forward_slope_mps_per_duty * d + fit_.forward_intercept_mps);
  if (d < 0.0) return std::min(0.0, fit_.backward_slope_mps_per_duty * d + fit_.backward_intercept_mps);
  return 0.0;
}

double WheelMotor::step(double duty, double dt_s) {
  const double target = steady_state_speed_mps(duty);
  drive_accel_mps2_ = (target - speed_mps_) / time_constant_s_;
  const double keep = std::exp(-dt_s / time_constant_s_);
  const double noise_std = noise_fraction_ * std::abs(target) * std::sqrt(1.0 - keep * keep);
  speed_mps_ = target + (speed_mps_ - target) * keep + noise_.gaussian(noise_std);
  return speed_mps_;
}

}  // namespace botlab::sim
