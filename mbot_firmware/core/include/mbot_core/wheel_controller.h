/* Wheel speed controller, one per wheel: calibrated feedforward plus PD feedback (and an
 * optional integral term, off by default), as in the ROB 550 report:
 *
 *   r  = lowpass(setpoint)                         10 Hz
 *   y  = lowpass(measured speed)                   10 Hz
 *   e  = r - y
 *   duty = sat( ff(r) + kp e + ki integral(e) + kd lowpass(de/dt) )     D filter 10 Hz
 *   sat = clamp to +-duty_limit (0.85)
 *
 * Derivative on the error, not on the measurement. The usual reason for derivative on the
 * measurement (PX4) is the kick a setpoint step puts into de/dt. Here the setpoint reaches the
 * error only through the 10 Hz low-pass, so e is continuous and de/dt bounded (a step of size S
 * gives at most 2 pi fc S before the D filter); the kick lasts ~2 filter time constants (~30 ms),
 * points towards the new setpoint and is clipped by the saturation. Derivative on the
 * measurement brakes every acceleration, including the one needed to follow r: with motor gain
 * g [m/s per duty] it adds g*kd of virtual inertia to tracking, and the report's kd = 0.4 (g ~ 1)
 * is several times a small motor's time constant. Derivative on the error only damps deviations
 * from the reference's own motion (de/dt = dr/dt - dy/dt is 0 while y follows r). Both see
 * encoder noise through the same path (speed filter, then D filter) and have the same loop
 * stability. Measured on the unit test's motor model (tau 50 ms, 10% weaker than calibrated,
 * 100 Hz, report gains): 0.5 s after a 0.5 m/s step the error is 10% on the error vs 17% on the
 * measurement; the price is that a 0.2 m/s step, whose kick saturates, overshoots by 14% instead
 * of not at all. With ki > 0 and a small kd, derivative on the error wins on every measure. The
 * course firmware templates also march their PID filter on the error.
 *
 * Steady state: without the integral term the loop is type 0; a feedforward that is off by a
 * fraction m leaves a speed error of about m / (1 + g kp), half of it at the report's kp = 1.
 * Set ki > 0 to remove it; the integrator then only integrates while the output is unsaturated or
 * the error drives it out of saturation, and its contribution is bounded by +-duty_limit.
 *
 * Loop rate: the discrete derivative gain is kd/dt. With the report's kd = 0.4 the test's motor
 * model is well damped at 100 Hz but oscillates at 50 Hz and 25 Hz; run at >= 100 Hz or lower kd
 * (kp 1, ki 5, kd 0.02 settles within 2% in 0.5 s at 25-100 Hz in that model). */
#ifndef MBOT_CORE_WHEEL_CONTROLLER_H
#define MBOT_CORE_WHEEL_CONTROLLER_H

#include "mbot_core/calibration.h"
#include "mbot_core/common.h"
#include "mbot_core/lowpass.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mbot_wheel_mode {
  MBOT_WHEEL_MODE_FF_PD = 0,   /* feedforward + feedback (the normal mode) */
  MBOT_WHEEL_MODE_FF_ONLY = 1, /* open loop through the calibration: shows its steady error */
  MBOT_WHEEL_MODE_PD_ONLY = 2  /* feedback only; needs no calibration */
} mbot_wheel_mode_t;
/* "PD" includes the integral term when ki > 0. */

typedef struct mbot_wheel_controller_params {
  float kp;                    /* duty per (m/s), >= 0 */
  float ki;                    /* duty per (m), >= 0 */
  float kd;                    /* duty per (m/s^2), >= 0 */
  float setpoint_cutoff_hz;    /* > 0 */
  float derivative_cutoff_hz;  /* > 0 */
  float speed_cutoff_hz;       /* > 0 */
  float duty_limit;            /* output bound, in (0, 1] */
  float speed_input_limit_mps; /* setpoint and measurement are clamped to +-this, > 0 */
  float stop_snap_mps;         /* >= 0; see MBOT_WHEEL_STOP_SNAP_MPS */
  mbot_wheel_mode_t mode;
} mbot_wheel_controller_params_t;

typedef struct mbot_wheel_controller {
  mbot_wheel_controller_params_t params;
  mbot_wheel_calib_t calib;
  mbot_lowpass_t setpoint_filter;   /* m/s */
  mbot_lowpass_t speed_filter;      /* m/s */
  mbot_lowpass_t derivative_filter; /* m/s^2 */
  float prev_error_mps;
  float integral_m; /* integral of the error, m */
  /* Last accepted update, for logging: the output and its parts before saturation. */
  float duty;
  float ff_duty;
  float p_duty;
  float i_duty;
  float d_duty;
} mbot_wheel_controller_t;

/* The report's gains and filters (params.h), mode FF_PD. */
mbot_wheel_controller_params_t mbot_wheel_controller_default_params(void);

/* MBOT_OK if every field is finite and in the range its comment gives. */
mbot_status_t mbot_wheel_controller_params_check(const mbot_wheel_controller_params_t *params);

/* Copies params and calib and starts at rest (all filters, error and output 0). calib may be
 * NULL only in PD_ONLY mode; otherwise it must pass mbot_wheel_calib_is_valid
 * (MBOT_ERR_BAD_PARAM). Nothing is written on refusal. */
mbot_status_t mbot_wheel_controller_init(mbot_wheel_controller_t *ctrl, const mbot_wheel_controller_params_t *params,
                                         const mbot_wheel_calib_t *calib);

/* Back to rest, keeping params and calibration. */
void mbot_wheel_controller_reset(mbot_wheel_controller_t *ctrl);

/* One control step: setpoint and measured wheel speed [m/s] over the last dt_s [s]. Writes the
 * new duty in [-duty_limit, duty_limit] to *duty (may be NULL; also in ctrl->duty). Refuses
 * non-finite inputs (MBOT_ERR_NONFINITE) or a dt not finite and > 0 (MBOT_ERR_BAD_DT): the state
 * is then unchanged and *duty receives the previous output. A zero setpoint with the robot at
 * rest gives exactly zero duty once the filters have decayed. */
mbot_status_t mbot_wheel_controller_update(mbot_wheel_controller_t *ctrl, float setpoint_mps, float measured_mps,
                                           float dt_s, float *duty);

#ifdef __cplusplus
}
#endif

#endif
