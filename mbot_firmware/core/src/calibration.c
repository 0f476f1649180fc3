#include "mbot_core/calibration.h"

#include <math.h>

#include "mbot_core/params.h"

static mbot_wheel_calib_t mirrored(float slope, float forward_intercept_mps) {
  mbot_wheel_calib_t c;
  c.forward.slope = slope;
  c.forward.intercept_mps = forward_intercept_mps;
  c.backward.slope = slope;
  c.backward.intercept_mps = -forward_intercept_mps;
  return c;
}

mbot_calibration_t mbot_calibration_default(void) {
  mbot_calibration_t c;
  c.left = mirrored(MBOT_CALIB_LEFT_FWD_SLOPE, MBOT_CALIB_LEFT_FWD_INTERCEPT_MPS);
  c.right = mirrored(MBOT_CALIB_RIGHT_FWD_SLOPE, MBOT_CALIB_RIGHT_FWD_INTERCEPT_MPS);
  return c;
}

mbot_calib_fit_params_t mbot_calib_fit_default_params(void) {
  mbot_calib_fit_params_t p;
  p.min_abs_duty = MBOT_CALIB_FIT_MIN_ABS_DUTY;
  p.min_abs_speed_mps = MBOT_CALIB_FIT_MIN_ABS_SPEED_MPS;
  p.top_fraction = MBOT_CALIB_FIT_TOP_FRACTION;
  p.min_samples = MBOT_CALIB_FIT_MIN_SAMPLES;
  return p;
}

static bool fit_params_valid(const mbot_calib_fit_params_t *p) {
  return isfinite(p->min_abs_duty) && p->min_abs_duty >= 0.0f && p->min_abs_duty < 1.0f &&
         isfinite(p->min_abs_speed_mps) && p->min_abs_speed_mps >= 0.0f && isfinite(p->top_fraction) &&
         p->top_fraction > 0.0f && p->top_fraction <= 1.0f && p->min_samples >= 2u;
}

mbot_status_t mbot_calib_fit_direction(const float *duty, const float *speed_mps, size_t n, mbot_direction_t direction,
                                       const mbot_calib_fit_params_t *params, mbot_affine_fit_t *fit, size_t *n_used) {
  if (n_used != NULL) *n_used = 0;
  if (duty == NULL || speed_mps == NULL || params == NULL || fit == NULL) return MBOT_ERR_NULL;
  if (direction != MBOT_DIR_FORWARD && direction != MBOT_DIR_BACKWARD) return MBOT_ERR_BAD_PARAM;
  if (!fit_params_valid(params)) return MBOT_ERR_BAD_PARAM;

  /* Work in the direction's own frame: s = +1 forward, -1 backward, so kept samples have
   * s*duty > 0 and s*speed > 0 and one code path serves both directions. */
  const float s = (direction == MBOT_DIR_FORWARD) ? 1.0f : -1.0f;
  float top_abs_duty = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(duty[i]) || !isfinite(speed_mps[i])) return MBOT_ERR_NONFINITE;
    const float d = s * duty[i];
    if (d > top_abs_duty) top_abs_duty = d;
  }
  const float max_kept_duty = params->top_fraction * top_abs_duty;

  size_t count = 0;
  float sum_d = 0.0f;
  float sum_v = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    const float d = s * duty[i];
    const float v = s * speed_mps[i];
    if (d > 0.0f && d >= params->min_abs_duty && d <= max_kept_duty && v >= params->min_abs_speed_mps && v > 0.0f) {
      ++count;
      sum_d += duty[i];
      sum_v += speed_mps[i];
    }
  }
  if (n_used != NULL) *n_used = count;
  if (count < params->min_samples) return MBOT_ERR_TOO_FEW_SAMPLES;

  const float inv_count = 1.0f / (float)count;
  const float mean_d = sum_d * inv_count;
  const float mean_v = sum_v * inv_count;
  float sxx = 0.0f;
  float sxy = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    const float d = s * duty[i];
    const float v = s * speed_mps[i];
    if (d > 0.0f && d >= params->min_abs_duty && d <= max_kept_duty && v >= params->min_abs_speed_mps && v > 0.0f) {
      const float dd = duty[i] - mean_d;
      sxx += dd * dd;
      sxy += dd * (speed_mps[i] - mean_v);
    }
  }
  /* Spread below ~1e-4 duty rms is a sweep that did not sweep. */
  if (!(sxx > 1.0e-8f * (float)count)) return MBOT_ERR_DEGENERATE;
  const float slope = sxy / sxx;
  const float intercept = mean_v - slope * mean_d;
  if (!isfinite(slope) || !isfinite(intercept)) return MBOT_ERR_DEGENERATE;
  fit->slope = slope;
  fit->intercept_mps = intercept;
  return MBOT_OK;
}

mbot_status_t mbot_calib_fit_wheel(const float *duty, const float *speed_mps, size_t n,
                                   const mbot_calib_fit_params_t *params, mbot_wheel_calib_t *calib) {
  if (calib == NULL) return MBOT_ERR_NULL;
  mbot_wheel_calib_t out;
  mbot_status_t st = mbot_calib_fit_direction(duty, speed_mps, n, MBOT_DIR_FORWARD, params, &out.forward, NULL);
  if (st != MBOT_OK) return st;
  st = mbot_calib_fit_direction(duty, speed_mps, n, MBOT_DIR_BACKWARD, params, &out.backward, NULL);
  if (st != MBOT_OK) return st;
  *calib = out;
  return MBOT_OK;
}

float mbot_affine_fit_zero_speed_duty(const mbot_affine_fit_t *fit) { return -fit->intercept_mps / fit->slope; }

bool mbot_affine_fit_is_valid(const mbot_affine_fit_t *fit, mbot_direction_t direction) {
  if (fit == NULL) return false;
  if (!isfinite(fit->slope) || !isfinite(fit->intercept_mps)) return false;
  if (!(fit->slope >= MBOT_CALIB_SLOPE_MIN && fit->slope <= MBOT_CALIB_SLOPE_MAX)) return false;
  const float s = (direction == MBOT_DIR_FORWARD) ? 1.0f : -1.0f;
  const float edge = s * mbot_affine_fit_zero_speed_duty(fit);
  return edge >= -MBOT_CALIB_DEADBAND_TOL_DUTY && edge <= MBOT_CALIB_DEADBAND_MAX_DUTY;
}

bool mbot_wheel_calib_is_valid(const mbot_wheel_calib_t *calib) {
  return calib != NULL && mbot_affine_fit_is_valid(&calib->forward, MBOT_DIR_FORWARD) &&
         mbot_affine_fit_is_valid(&calib->backward, MBOT_DIR_BACKWARD);
}

bool mbot_calibration_is_valid(const mbot_calibration_t *calib) {
  return calib != NULL && mbot_wheel_calib_is_valid(&calib->left) && mbot_wheel_calib_is_valid(&calib->right);
}

float mbot_calib_feedforward(const mbot_wheel_calib_t *calib, float speed_mps) {
  if (calib == NULL || !isfinite(speed_mps) || speed_mps == 0.0f) return 0.0f;
  float duty;
  if (speed_mps > 0.0f) {
    duty = (speed_mps - calib->forward.intercept_mps) / calib->forward.slope;
    if (!(duty > 0.0f)) duty = 0.0f; /* intercept within the tolerance above 0, or NaN */
  } else {
    duty = (speed_mps - calib->backward.intercept_mps) / calib->backward.slope;
    if (!(duty < 0.0f)) duty = 0.0f;
  }
  return isfinite(duty) ? duty : 0.0f;
}

float mbot_calib_predict_speed(const mbot_wheel_calib_t *calib, float duty) {
  if (calib == NULL || !isfinite(duty)) return 0.0f;
  float speed = 0.0f;
  if (duty > 0.0f) {
    speed = calib->forward.slope * duty + calib->forward.intercept_mps;
    if (speed < 0.0f) speed = 0.0f;
  } else if (duty < 0.0f) {
    speed = calib->backward.slope * duty + calib->backward.intercept_mps;
    if (speed > 0.0f) speed = 0.0f;
  }
  return speed;
}
