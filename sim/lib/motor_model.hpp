#pragma once
// One wheel's DC gear motor, from PWM duty to wheel rim speed.
//
// Speeds are "fit speeds": the wheel's angular speed times MotorOptions::fit_wheel_radius_m, the
// nominal radius the firmware's encoders assume. The calibration fits are in these units, so a
// calibration sweep through the encoders recovers them whatever the true tyre radius; the body
// moves with angular speed x true radius (robot_body.hpp).
//
// Steady state: the motor sees the effective duty d_eff = clamp(duty, -1, 1) * V_batt / V_nominal
// (the fit was measured at V_nominal), and turns at the affine speed of the calibration
// convention of mbot_core/calibration.h:
//     speed_ss = slope_fwd * d_eff + intercept_fwd   if that is > 0 and d_eff > 0
//              = slope_bwd * d_eff + intercept_bwd   if that is < 0 and d_eff < 0
//              = 0                                   otherwise (the deadband)
// Dynamics: a first-order lag towards speed_ss with time constant tau, discretised exactly for
// each step (speed += (speed_ss - speed)(1 - exp(-dt/tau))), plus Ornstein-Uhlenbeck noise whose
// stationary standard deviation is noise_fraction * |speed_ss|, so a stopped motor is still and
// the noise does not depend on the step size. A non-finite duty is treated as 0 (motor off).
#include "mbot_core/params.h"
#include "botlab/common/random.hpp"

namespace botlab::sim {

struct WheelMotorFit {
  double forward_slope_mps_per_duty = 1.0;   // > 0
  double forward_intercept_mps = 0.0;        // <= 0: zero speed at duty -intercept/slope
  double backward_slope_mps_per_duty = 1.0;  // > 0
  double backward_intercept_mps = 0.0;       // >= 0
};

struct MotorOptions {
  // Default plant: the course report's fits (mbot_core params.h), backward mirrored, so the
  // default robot matches the firmware's default calibration at the nominal voltage.
  WheelMotorFit left{MBOT_CALIB_LEFT_FWD_SLOPE, MBOT_CALIB_LEFT_FWD_INTERCEPT_MPS, MBOT_CALIB_LEFT_FWD_SLOPE,
                     -MBOT_CALIB_LEFT_FWD_INTERCEPT_MPS};
  WheelMotorFit right{MBOT_CALIB_RIGHT_FWD_SLOPE, MBOT_CALIB_RIGHT_FWD_INTERCEPT_MPS, MBOT_CALIB_RIGHT_FWD_SLOPE,
                      -MBOT_CALIB_RIGHT_FWD_INTERCEPT_MPS};
  // Lag of the loaded wheel (motor, gearbox and its share of the robot's inertia). Assumed, not
  // measured. With the report's wheel gains (kd 0.4 on the error) and the 1560-tick encoders,
  // the firmware's 100 Hz loop chatters for lags below ~0.07 s and drives 6% (0.05 s) to 15%
  // (0.03 s) too fast at low speed; the report's tuning implies a plant at least this slow.
  double time_constant_s = 0.1;     // [s]
  double noise_fraction = 0.02;     // speed noise std / |steady-state speed|, >= 0
  double battery_voltage_v = 12.0;  // MBot Classic 12 V pack, > 0
  double nominal_voltage_v = 12.0;  // voltage the fits were measured at, > 0
  // Speeds are angular speed x this radius [m] (above), > 0.
  double fit_wheel_radius_m = MBOT_CLASSIC_WHEEL_RADIUS_M;

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

class WheelMotor {
 public:
  WheelMotor(const WheelMotorFit& fit, const MotorOptions& options, Rng noise);

  // Steady-state rim speed [m/s] for a duty (the rule above, no noise).
  double steady_state_speed_mps(double duty) const;
  // Advances dt_s [s] with the duty held; returns the new fit speed [m/s].
  double step(double duty, double dt_s);
  double speed_mps() const { return speed_mps_; }
  // Wheel angular speed [rad/s] now.
  double angular_speed_radps() const { return speed_mps_ / fit_wheel_radius_m_; }
  // The lag's drive (speed_ss - speed) / tau at the start of the last step [m/s^2]: the
  // acceleration the motor asked of the tyre, without the noise.
  double drive_accel_mps2() const { return drive_accel_mps2_; }

 private:
  WheelMotorFit fit_;
  double time_constant_s_;
  double noise_fraction_;
  double voltage_ratio_;
  double fit_wheel_radius_m_;
  Rng noise_;
  double speed_mps_ = 0.0;
  double drive_accel_mps2_ = 0.0;
};

}  // namespace botlab::sim
