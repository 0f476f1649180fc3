#pragma once
// Wheel slip: how a wheel's ground travel differs from its rim travel.
//
// A wheel's ground speed is its rim speed times (1 - s). The slip s of each wheel is the sum of
//   - a constant fraction (a worn or dusty tyre),
//   - the scripted slip events active at that time (--slip-event: a wheel losing its grip for a
//     while, e.g. s = 1 for 50 ms as it goes over an edge, the bump gyrodometry exists for),
//   - random slip: x(t) * (noise_std + noise_std_per_mps2 |a| + noise_std_per_radps |w|), with
//     x an Ornstein-Uhlenbeck process of unit stationary variance and correlation time
//     noise_correlation_s, independent per wheel; a the wheel's rim acceleration and w the
//     body's turn rate, each low-passed with time constant kSlipDemandTimeConstantS, since
//     sustained traction demand (accelerating) and tyre scrub (turning) are what makes a tyre
//     creep (Wong, "Theory of Ground Vehicles", ch. 1: slip grows with the tractive force), not
//     the 100 Hz duty chatter of the wheel controllers, which averages out.
// The total is clamped to [-1, 1] (s < 0: the wheel skids, the ground moving faster than the
// rim). Encoders count rim travel and the body moves with ground travel, so slip corrupts
// odometry but not the gyro.
//
// The OU process is advanced exactly for any step, x' = x k + sqrt(1 - k^2) N(0, 1) with
// k = exp(-dt / tau), so its statistics do not depend on the physics rate. With all three noise
// stds 0 no random number is drawn and the slip is exactly the constant plus the events.
#include <vector>

#include "botlab/common/time.hpp"
#include "botlab/common/random.hpp"

namespace botlab::sim {

// Time constant of the low-pass on |a| and |w| above [s].
inline constexpr double kSlipDemandTimeConstantS = 0.1;

struct SlipEvent {
  double start_s = 0.0;         // simulated time the event starts [s], >= 0
  double duration_s = 0.0;      // > 0
  double left_fraction = 0.0;   // in [0, 1]
  double right_fraction = 0.0;  // in [0, 1]
};

struct SlipOptions {
  double left_fraction = 0.0;   // constant slip, in [0, 1)
  double right_fraction = 0.0;  // constant slip, in [0, 1)
  std::vector<SlipEvent> events;
  // Random slip (the rule above). Defaults: the "realistic" preset (noise_presets.hpp), chosen
  // so that slip alone moves a straight 10 m drive's odometry a few cm from the truth.
  double noise_std = 0.0015;           // slip fraction std at constant speed, >= 0
  double noise_std_per_mps2 = 0.004;   // extra std per m/s^2 of rim acceleration, >= 0
  double noise_std_per_radps = 0.002;  // extra std per rad/s of turn rate, >= 0
  double noise_correlation_s = 0.05;   // OU correlation time [s], > 0

  bool has_noise() const { return noise_std > 0.0 || noise_std_per_mps2 > 0.0 || noise_std_per_radps > 0.0; }

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

struct WheelSlip {
  double left = 0.0;
  double right = 0.0;
};

// The constant plus the scripted slip of each wheel at a time (no random part), each capped at 1.
WheelSlip scripted_slip_at(const SlipOptions& options, TimestampUs t_us);

class SlipModel {
 public:
  SlipModel(const SlipOptions& options, uint64_t seed);

  // The slip of each wheel over the physics step [t_us, t_us + dt_s) given the rim
  // accelerations [m/s^2] and the body turn rate [rad/s] at its start; advances the random part.
  WheelSlip step(TimestampUs t_us, double dt_s, double left_accel_mps2, double right_accel_mps2,
                 double turn_rate_radps);

 private:
  double random_part(Rng& noise, double& state, double keep, double std);
  void set_dt(double dt_s);

  SlipOptions options_;
  Rng left_noise_;
  Rng right_noise_;
  double left_state_ = 0.0;  // OU state, unit variance
  double right_state_ = 0.0;
  double left_accel_mps2_ = 0.0;  // low-passed demands
  double right_accel_mps2_ = 0.0;
  double turn_rate_radps_ = 0.0;
  double last_dt_s_ = -1.0;   // the step the two factors below are for
  double keep_ = 0.0;         // exp(-dt / noise_correlation_s)
  double demand_gain_ = 0.0;  // 1 - exp(-dt / kSlipDemandTimeConstantS)
};

}  // namespace botlab::sim
