#include "mbot_app/calib_sweep.h"

#include <math.h>

mbot_calib_sweep_params_t mbot_calib_sweep_default_params(void) {
  mbot_calib_sweep_params_t p;
  p.duty_step = 0.05f;
  p.max_duty = 0.8f;
  p.settle_s = 0.6f;
  p.measure_s = 0.5f;
  return p;
}

void mbot_calib_sweep_init(mbot_calib_sweep_t *sweep) {
  sweep->params = mbot_calib_sweep_default_params();
  sweep->fit_params = mbot_calib_fit_default_params();
  sweep->left_encoder = mbot_encoder_default_params();
  sweep->right_encoder = mbot_encoder_default_params();
  sweep->state = MBOT_CALIB_SWEEP_IDLE;
  sweep->n_total = 0u;
  sweep->n_done = 0u;
  sweep->measuring = false;
  sweep->phase_s = 0.0f;
  sweep->start_left_ticks = 0;
  sweep->start_right_ticks = 0;
  sweep->result = mbot_calibration_default();
  sweep->left_status = MBOT_OK;
  sweep->right_status = MBOT_OK;
}

float mbot_calib_sweep_duty_at(float duty_step, size_t k) {
  const float magnitude = (float)(k / 2u + 1u) * duty_step;
  return (k % 2u == 0u) ? magnitude : -magnitude;
}

static bool pos_finite(float v) { return isfinite(v) && v > 0.0f; }

mbot_status_t mbot_calib_sweep_start(mbot_calib_sweep_t *sweep, const mbot_calib_sweep_params_t *params,
                                     const mbot_calib_fit_params_t *fit_params,
                                     const mbot_encoder_params_t *left_encoder,
                                     const mbot_encoder_params_t *right_encoder) {
  if (sweep == NULL || params == NULL || fit_params == NULL || left_encoder == NULL || right_encoder == NULL) {
    return MBOT_ERR_NULL;
  }
  if (!pos_finite(params->duty_step) || params->duty_step > 1.0f || !isfinite(params->max_duty) ||
      params->max_duty < params->duty_step || params->max_duty > 1.0f || !pos_finite(params->settle_s) ||
      !pos_finite(params->measure_s) || !mbot_encoder_params_valid(left_encoder) ||
      !mbot_encoder_params_valid(right_encoder)) {
    return MBOT_ERR_BAD_PARAM;
  }
  const long magnitudes = lroundf(params->max_duty / params->duty_step);
  const size_t n_total = 2u * (size_t)magnitudes;
  if (n_total > MBOT_CALIB_SWEEP_MAX_SAMPLES) return MBOT_ERR_BAD_PARAM;

  mbot_calib_sweep_init(sweep);
  sweep->params = *params;
  sweep->fit_params = *fit_params;
  sweep->left_encoder = *left_encoder;
  sweep->right_encoder = *right_encoder;
  sweep->n_total = n_total;
  sweep->state = MBOT_CALIB_SWEEP_RUNNING;
  return MBOT_OK;
}

void mbot_calib_sweep_abort(mbot_calib_sweep_t *sweep) {
  if (sweep != NULL && sweep->state == MBOT_CALIB_SWEEP_RUNNING) {
    sweep->state = MBOT_CALIB_SWEEP_ABORTED;
  }
}

static void sweep_finish(mbot_calib_sweep_t *s) {
  mbot_calibration_t c = s->result;
  s->left_status = mbot_calib_fit_wheel(s->duty, s->left_mps, s->n_done, &s->fit_params, &c.left);
  s->right_status = mbot_calib_fit_wheel(s->duty, s->right_mps, s->n_done, &s->fit_params, &c.right);
  const bool ok = s->left_status == MBOT_OK && s->right_status == MBOT_OK && mbot_calibration_is_valid(&c);
  if (ok) s->result = c;
  s->state = ok ? MBOT_CALIB_SWEEP_DONE : MBOT_CALIB_SWEEP_FAILED;
}

mbot_calib_sweep_state_t mbot_calib_sweep_step(mbot_calib_sweep_t *sweep, int32_t left_ticks, int32_t right_ticks,
                                               float dt_s, float *duty) {
  mbot_calib_sweep_t *s = sweep;
  *duty = 0.0f;
  if (s->state != MBOT_CALIB_SWEEP_RUNNING) return s->state;
  const float current_duty = mbot_calib_sweep_duty_at(s->params.duty_step, s->n_done);
  if (!pos_finite(dt_s)) {
    *duty = current_duty;
    return s->state;
  }

  s->phase_s += dt_s;
  if (!s->measuring) {
    if (s->phase_s >= s->params.settle_s) {
      s->measuring = true;
      s->phase_s = 0.0f;
      s->start_left_ticks = left_ticks;
      s->start_right_ticks = right_ticks;
    }
    *duty = current_duty;
    return s->state;
  }
  if (s->phase_s < s->params.measure_s) {
    *duty = current_duty;
    return s->state;
  }

  const float window_s = s->phase_s;
  const int32_t dl = mbot_encoder_tick_delta(s->start_left_ticks, left_ticks);
  const int32_t dr = mbot_encoder_tick_delta(s->start_right_ticks, right_ticks);
  s->duty[s->n_done] = current_duty;
  s->left_mps[s->n_done] = mbot_encoder_ticks_to_m(&s->left_encoder, dl) / window_s;
  s->right_mps[s->n_done] = mbot_encoder_ticks_to_m(&s->right_encoder, dr) / window_s;
  s->n_done += 1u;
  s->measuring = false;
  s->phase_s = 0.0f;
  if (s->n_done == s->n_total) {
    sweep_finish(s);
    return s->state;
  }
  *duty = mbot_calib_sweep_duty_at(s->params.duty_step, s->n_done);
  return s->state;
}
