#include "mbot_core/wheel_controller.h"

#include <math.h>
#include <stddef.h>

#include "mbot_core/params.h"

mbot_wheel_controller_params_t mbot_wheel_controller_default_params(void) {
  mbot_wheel_controller_params_t p;
  p.kp = MBOT_WHEEL_KP;
  p.ki = MBOT_WHEEL_KI;
  p.kd = MBOT_WHEEL_KD;
  p.setpoint_cutoff_hz = MBOT_WHEEL_SETPOINT_CUTOFF_HZ;
  p.derivative_cutoff_hz = MBOT_WHEEL_DERIVATIVE_CUTOFF_HZ;
  p.speed_cutoff_hz = MBOT_WHEEL_SPEED_CUTOFF_HZ;
  p.duty_limit = MBOT_WHEEL_DUTY_LIMIT;
  p.speed_input_limit_mps = MBOT_WHEEL_SPEED_INPUT_LIMIT_MPS;
  p.stop_snap_mps = MBOT_WHEEL_STOP_SNAP_MPS;
  p.mode = MBOT_WHEEL_MODE_FF_PD;
  return p;
}

static bool nonneg_finite(float v) { return isfinite(v) && v >= 0.0f; }
static bool pos_finite(float v) { return isfinite(v) && v > 0.0f; }

static float clampf(float v, float limit) {
  if (v > limit) return limit;
  if (v < -limit) return -limit;
  return v;
}

mbot_status_t mbot_wheel_controller_params_check(const mbot_wheel_controller_params_t *p) {
  if (p == NULL) return MBOT_ERR_NULL;
  const bool ok =
      nonneg_finite(p->kp) && nonneg_finite(p->ki) && nonneg_finite(p->kd) && pos_finite(p->setpoint_cutoff_hz) &&
      pos_finite(p->derivative_cutoff_hz) && pos_finite(p->speed_cutoff_hz) && pos_finite(p->duty_limit) &&
      p->duty_limit <= 1.0f && pos_finite(p->speed_input_limit_mps) && nonneg_finite(p->stop_snap_mps) &&
      (p->mode == MBOT_WHEEL_MODE_FF_PD || p->mode == MBOT_WHEEL_MODE_FF_ONLY || p->mode == MBOT_WHEEL_MODE_PD_ONLY);
  return ok ? MBOT_OK : MBOT_ERR_BAD_PARAM;
}

mbot_status_t mbot_wheel_controller_init(mbot_wheel_controller_t *ctrl, const mbot_wheel_controller_params_t *params,
                                         const mbot_wheel_calib_t *calib) {
  if (ctrl == NULL || params == NULL) return MBOT_ERR_NULL;
  const mbot_status_t st = mbot_wheel_controller_params_check(params);
  if (st != MBOT_OK) return st;
  if (calib == NULL && params->mode != MBOT_WHEEL_MODE_PD_ONLY) return MBOT_ERR_NULL;
  if (calib != NULL && !mbot_wheel_calib_is_valid(calib)) return MBOT_ERR_BAD_PARAM;

  ctrl->params = *params;
  if (calib != NULL) {
    ctrl->calib = *calib;
  } else {
    ctrl->calib.forward.slope = 0.0f; /* never read in PD_ONLY mode */
    ctrl->calib.forward.intercept_mps = 0.0f;
    ctrl->calib.backward = ctrl->calib.forward;
  }
  /* Cutoffs were checked above, so these cannot fail. */
  (void)mbot_lowpass_init(&ctrl->setpoint_filter, params->setpoint_cutoff_hz, 0.0f);
  (void)mbot_lowpass_init(&ctrl->speed_filter, params->speed_cutoff_hz, 0.0f);
  (void)mbot_lowpass_init(&ctrl->derivative_filter, params->derivative_cutoff_hz, 0.0f);
  mbot_wheel_controller_reset(ctrl);
  return MBOT_OK;
}

void mbot_wheel_controller_reset(mbot_wheel_controller_t *ctrl) {
  if (ctrl == NULL) return;
  ctrl->setpoint_filter.y = 0.0f;
  ctrl->speed_filter.y = 0.0f;
  ctrl->derivative_filter.y = 0.0f;
  ctrl->prev_error_mps = 0.0f;
  ctrl->integral_m = 0.0f;
  ctrl->duty = 0.0f;
  ctrl->ff_duty = 0.0f;
  ctrl->p_duty = 0.0f;
  ctrl->i_duty = 0.0f;
  ctrl->d_duty = 0.0f;
}

mbot_status_t mbot_wheel_controller_update(mbot_wheel_controller_t *ctrl, float setpoint_mps, float measured_mps,
                                           float dt_s, float *duty) {
  if (ctrl == NULL) return MBOT_ERR_NULL;
  if (duty != NULL) *duty = ctrl->duty;
  if (!pos_finite(dt_s)) return MBOT_ERR_BAD_DT;
  if (!isfinite(setpoint_mps) || !isfinite(measured_mps)) return MBOT_ERR_NONFINITE;

  const mbot_wheel_controller_params_t *p = &ctrl->params;
  const float sp = clampf(setpoint_mps, p->speed_input_limit_mps);
  const float meas = clampf(measured_mps, p->speed_input_limit_mps);

  /* Work on copies and commit at the end, so a refusal leaves the state untouched. Inputs are
   * clamped to +-speed_input_limit; a filter update that would overflow (only for a dt near
   * the smallest float) keeps its old value, and the final check refuses anything non-finite
   * that absurd gains could still produce. */
  mbot_lowpass_t sp_f = ctrl->setpoint_filter;
  mbot_lowpass_t meas_f = ctrl->speed_filter;
  mbot_lowpass_t d_f = ctrl->derivative_filter;
  (void)mbot_lowpass_update(&sp_f, sp, dt_s);
  if (sp == 0.0f && fabsf(sp_f.y) < p->stop_snap_mps) sp_f.y = 0.0f;
  (void)mbot_lowpass_update(&meas_f, meas, dt_s);

  const float error = sp_f.y - meas_f.y;
  (void)mbot_lowpass_update(&d_f, (error - ctrl->prev_error_mps) / dt_s, dt_s);

  /* Each term of the output [duty]: feedforward, proportional, integral, derivative. */
  float ff_duty = 0.0f;
  float p_duty = 0.0f;
  float d_duty = 0.0f;
  float i_duty = 0.0f;
  float integral = ctrl->integral_m;
  if (p->mode != MBOT_WHEEL_MODE_PD_ONLY) ff_duty = mbot_calib_feedforward(&ctrl->calib, sp_f.y);
  if (p->mode != MBOT_WHEEL_MODE_FF_ONLY) {
    p_duty = p->kp * error;
    d_duty = p->kd * d_f.y;
    if (p->ki > 0.0f) {
      /* Conditional integration (clamping anti-windup): integrate unless the output is already
       * saturated in the direction this error would push it. */
      const float candidate = integral + error * dt_s;
      const float i_candidate = clampf(p->ki * candidate, p->duty_limit);
      const float u = ff_duty + p_duty + d_duty + i_candidate;
      const bool pushes_further = (u > p->duty_limit && error > 0.0f) || (u < -p->duty_limit && error < 0.0f);
      if (!pushes_further) integral = i_candidate / p->ki;
      i_duty = p->ki * integral;
    }
  }
  const float out = clampf(ff_duty + p_duty + i_duty + d_duty, p->duty_limit);
  if (!isfinite(out) || !isfinite(integral)) return MBOT_ERR_NONFINITE;

  ctrl->setpoint_filter = sp_f;
  ctrl->speed_filter = meas_f;
  ctrl->derivative_filter = d_f;
  ctrl->prev_error_mps = error;
  ctrl->integral_m = integral;
  ctrl->duty = out;
  ctrl->ff_duty = ff_duty;
  ctrl->p_duty = p_duty;
  ctrl->i_duty = i_duty;
  ctrl->d_duty = d_duty;
  if (duty != NULL) *duty = out;
  return MBOT_OK;
}
