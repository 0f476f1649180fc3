/* Open-loop motor calibration: affine fits of wheel speed against PWM duty, and their inverse,
 * the feedforward duty for a wanted wheel speed.
 *
 * Fit convention, used everywhere in the core:
 *     speed [m/s] = slope [m/s per unit duty] * duty + intercept [m/s]
 * fitted separately per wheel and per direction. Duty is signed in [-1, 1]; positive duty and
 * positive speed both mean "this wheel drives the robot forward" (polarity is applied by the
 * encoder and motor layers before the core sees either).
 *  - forward fit (duty > 0): slope > 0, intercept <= 0; zero speed at duty = -intercept/slope,
 *    the forward deadband edge. The report's left fit (slope 0.9977, intercept -0.07) stops
 *    at duty ~0.070, its right fit (0.97, -0.0633) at ~0.065; both give ~0.93 m/s at duty 1.
 *  - backward fit (duty < 0): slope > 0, intercept >= 0; zero speed at duty = -intercept/slope
 *    <= 0. The defaults mirror the forward fit: speed = slope * duty - forward_intercept.
 * Between the two zero crossings the wheel does not turn (the deadband). */
#ifndef MBOT_CORE_CALIBRATION_H
#define MBOT_CORE_CALIBRATION_H

#include <stdbool.h>
#include <stddef.h>

#include "mbot_core/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mbot_direction {
  MBOT_DIR_FORWARD = 0, /* duty > 0 */
  MBOT_DIR_BACKWARD = 1 /* duty < 0 */
} mbot_direction_t;

typedef struct mbot_affine_fit {
  float slope;         /* m/s per unit duty */
  float intercept_mps; /* m/s */
} mbot_affine_fit_t;

typedef struct mbot_wheel_calib {
  mbot_affine_fit_t forward;
  mbot_affine_fit_t backward;
} mbot_wheel_calib_t;

typedef struct mbot_calibration {
  mbot_wheel_calib_t left;
  mbot_wheel_calib_t right;
} mbot_calibration_t;

/* Which sweep samples a fit uses. A sample of the fitted direction is kept only if
 *   min_abs_duty <= |duty| <= top_fraction * (largest |duty| of that direction in the sweep)
 * and the wheel turned in the commanded direction at |speed| >= min_abs_speed_mps.
 * The lower bounds drop the deadband and its non-linear edge (stiction), the upper bound the
 * flattening near full duty (supply sag, back-EMF limit). */
typedef struct mbot_calib_fit_params {
  float min_abs_duty;      /* in [0, 1) */
  float min_abs_speed_mps; /* >= 0 */
  float top_fraction;      /* in (0, 1] */
  size_t min_samples;      /* >= 2 */
} mbot_calib_fit_params_t;

/* The report's fits (params.h), backward mirrored from forward. */
mbot_calibration_t mbot_calibration_default(void);
mbot_calib_fit_params_t mbot_calib_fit_default_params(void);

/* Ordinary least squares of speed on duty over the kept samples (rule above), computed with
 * centred sums so float keeps its precision. Refuses NULL arrays, any non-finite sample
 * (MBOT_ERR_NONFINITE: clean the sweep first), bad params (MBOT_ERR_BAD_PARAM), fewer than
 * min_samples kept samples (MBOT_ERR_TOO_FEW_SAMPLES), or kept duties without spread
 * (MBOT_ERR_DEGENERATE). The result is not range-checked: pass it to mbot_affine_fit_is_valid.
 * n_used (may be NULL) receives the number of kept samples, also on refusal. */
mbot_status_t mbot_calib_fit_direction(const float *duty, const float *speed_mps, size_t n, mbot_direction_t direction,
                                       const mbot_calib_fit_params_t *params, mbot_affine_fit_t *fit, size_t *n_used);

/* Both directions of one wheel from one sweep; *calib is written only if both fits succeed. */
mbot_status_t mbot_calib_fit_wheel(const float *duty, const float *speed_mps, size_t n,
                                   const mbot_calib_fit_params_t *params, mbot_wheel_calib_t *calib);

/* Duty in [-1, 1] at which the fit predicts zero speed: -intercept / slope. */
float mbot_affine_fit_zero_speed_duty(const mbot_affine_fit_t *fit);

/* True if finite, MBOT_CALIB_SLOPE_MIN <= slope <= MBOT_CALIB_SLOPE_MAX, and the zero-speed duty
 * lies on the direction's side of 0 (within MBOT_CALIB_DEADBAND_TOL_DUTY) and no further out
 * than MBOT_CALIB_DEADBAND_MAX_DUTY. The firmware refuses to load a calibration failing this. */
bool mbot_affine_fit_is_valid(const mbot_affine_fit_t *fit, mbot_direction_t direction);
bool mbot_wheel_calib_is_valid(const mbot_wheel_calib_t *calib);
bool mbot_calibration_is_valid(const mbot_calibration_t *calib);

/* Feedforward duty for a wheel speed [m/s], the fit inverted: duty = (speed - intercept)/slope
 * with the forward fit for speed > 0 and the backward fit for speed < 0; exactly 0 for speed 0
 * or non-finite speed. The sign of the duty always equals the sign of the speed. Not clamped to
 * [-1, 1]: the controller saturates its total output. Assumes a valid calibration. */
float mbot_calib_feedforward(const mbot_wheel_calib_t *calib, float speed_mps);

/* Speed [m/s] the fit predicts for a duty: the forward or backward line outside the deadband,
 * 0 inside it and for non-finite duty. Inverse of mbot_calib_feedforward for non-zero speeds. */
float mbot_calib_predict_speed(const mbot_wheel_calib_t *calib, float duty);

#ifdef __cplusplus
}
#endif

#endif
