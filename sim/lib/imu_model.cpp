#include "sim/lib/imu_model.hpp"

#include <cmath>
#include <stdexcept>

namespace botlab::sim {

void ImuOptions::check() const {
  const ImuOptions& o = *this;
  if (!std::isfinite(o.gyro_noise_density_radps_per_sqrthz) || o.gyro_noise_density_radps_per_sqrthz < 0.0) {
    throw std::invalid_argument("ImuOptions: gyro_noise_density_radps_per_sqrthz must be finite and >= 0");
  }
  if (!std::isfinite(o.gyro_bias_radps)) {
    throw std::invalid_argument("ImuOptions: gyro_bias_radps must be finite");
  }
  if (!std::isfinite(o.gyro_bias_std_radps) || o.gyro_bias_std_radps < 0.0) {
    throw std::invalid_argument("ImuOptions: gyro_bias_std_radps must be finite and >= 0");
  }
}

ImuModel::ImuModel(const ImuOptions& options, uint64_t seed)
    : noise_density_((options.check(), options.gyro_noise_density_radps_per_sqrthz)),
      noise_(seed, "gyro"),
      bias_radps_(options.gyro_bias_radps + Rng(seed, "gyro_bias").gaussian(options.gyro_bias_std_radps)) {}

void ImuModel::integrate(double yaw_rate_radps, double forward_speed_mps, double dt_s) {
  const double dyaw = (yaw_rate_radps + bias_radps_) * dt_s + noise_.gaussian(noise_density_ * std::sqrt(dt_s));
  angle_rad_ += dyaw;
  last_rate_radps_ = dyaw / dt_s;
  accel_x_mps2_ = (forward_speed_mps - speed_mps_) / dt_s;
  accel_y_mps2_ = forward_speed_mps * yaw_rate_radps;
  speed_mps_ = forward_speed_mps;
}

ImuSample ImuModel::read(TimestampUs now_us) {
  ImuSample r;
  if (has_read_ && now_us > last_read_us_) {
    r.gyro_z_radps = (angle_rad_ - angle_at_last_read_rad_) / us_to_seconds(now_us - last_read_us_);
  } else {
    r.gyro_z_radps = last_rate_radps_;
  }
  r.accel_x_mps2 = accel_x_mps2_;
  r.accel_y_mps2 = accel_y_mps2_;
  angle_at_last_read_rad_ = angle_rad_;
  last_read_us_ = now_us;
  has_read_ = true;
  return r;
}

}  // namespace botlab::sim
