#pragma once
// The IMU as the firmware uses it: a z-axis rate gyro (the firmware integrates the yaw itself).
//
// Gyro model: measured rate = true yaw rate + bias + white noise of density sigma
// [rad/s/sqrt(Hz)]. The measured angle is integrated at every physics step, the noise entering
// as an angle random walk (angle += (rate + bias) dt + sigma sqrt(dt) N(0, 1)), so its
// statistics do not depend on the step size; a sample reports the mean measured rate since the
// previous sample (an ideal integrate-and-dump anti-aliasing filter), so the firmware's
// integration of the samples recovers the measured angle exactly. The bias is a constant per
// run, gyro_bias_radps + N(0, gyro_bias_std_radps^2) drawn from the seed: the residual after the
// firmware's start-up gyro calibration.
//
// Defaults: ICM-20948 (MBot control board) gyro noise density 0.015 deg/s/sqrt(Hz) from its
// datasheet; residual bias spread 0.03 deg/s. Accelerations are the true body accelerations
// (forward, lateral = v w, and gravity), noise-free.
#include "botlab/common/time.hpp"
#include "botlab/common/random.hpp"

namespace botlab::sim {

struct ImuOptions {
  double gyro_noise_density_radps_per_sqrthz = 2.618e-4;  // >= 0
  double gyro_bias_radps = 0.0;                           // finite
  double gyro_bias_std_radps = 5.2e-4;                    // >= 0

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

struct ImuSample {
  double gyro_z_radps = 0.0;  // mean measured rate since the previous sample
  double accel_x_mps2 = 0.0;  // forward
  double accel_y_mps2 = 0.0;  // left
  double accel_z_mps2 = 9.80665;
};

class ImuModel {
 public:
  ImuModel(const ImuOptions& options, uint64_t seed);

  // Integrates one physics step: true yaw rate [rad/s] and forward speed [m/s] over dt_s [s].
  void integrate(double yaw_rate_radps, double forward_speed_mps, double dt_s);
  // The sample at now_us; starts the next averaging interval.
  ImuSample read(TimestampUs now_us);
  // The measured (noisy, biased) angle integrated since the start, unwrapped [rad].
  double measured_angle_rad() const { return angle_rad_; }

  double bias_radps() const { return bias_radps_; }

 private:
  double noise_density_;
  Rng noise_;
  double bias_radps_;
  double angle_rad_ = 0.0;
  double angle_at_last_read_rad_ = 0.0;
  TimestampUs last_read_us_ = 0;
  bool has_read_ = false;
  double last_rate_radps_ = 0.0;  // measured rate of the latest step, for the first reading
  double speed_mps_ = 0.0;
  double accel_x_mps2_ = 0.0;
  double accel_y_mps2_ = 0.0;
};

}  // namespace botlab::sim
