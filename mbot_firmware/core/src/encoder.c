#include "mbot_core/encoder.h"

#include <math.h>
#include <stddef.h>

#include "mbot_core/params.h"

mbot_encoder_params_t mbot_encoder_default_params(void) {
  mbot_encoder_params_t p;
  p.ticks_per_rev = MBOT_CLASSIC_TICKS_PER_WHEEL_REV;
  p.wheel_radius_m = MBOT_CLASSIC_WHEEL_RADIUS_M;
  p.polarity = 1;
  return p;
}

bool mbot_encoder_params_valid(const mbot_encoder_params_t *p) {
  return p != NULL && p->ticks_per_rev > 0 && isfinite(p->wheel_radius_m) && p->wheel_radius_m > 0.0f &&
         (p->polarity == 1 || p->polarity == -1);
}

/* Unsigned subtraction is defined modulo 2^N; converting the result back to signed is done by
 * hand because an out-of-range unsigned-to-signed conversion is implementation-defined in C. */
int32_t mbot_encoder_tick_delta(int32_t prev_ticks, int32_t now_ticks) {
  const uint32_t d = (uint32_t)now_ticks - (uint32_t)prev_ticks;
  if (d <= (uint32_t)INT32_MAX) return (int32_t)d;
  return -(int32_t)(UINT32_MAX - d) - 1;
}

int64_t mbot_encoder_tick_delta64(int64_t prev_ticks, int64_t now_ticks) {
  const uint64_t d = (uint64_t)now_ticks - (uint64_t)prev_ticks;
  if (d <= (uint64_t)INT64_MAX) return (int64_t)d;
  return -(int64_t)(UINT64_MAX - d) - 1;
}

float mbot_encoder_ticks_to_m(const mbot_encoder_params_t *p, int32_t delta_ticks) {
  const float m_per_tick = MBOT_TWO_PI_F * p->wheel_radius_m / (float)p->ticks_per_rev;
  return (float)p->polarity * (float)delta_ticks * m_per_tick;
}

mbot_status_t mbot_encoder_init(mbot_encoder_t *enc, const mbot_encoder_params_t *params) {
  if (enc == NULL || params == NULL) return MBOT_ERR_NULL;
  if (!mbot_encoder_params_valid(params)) return MBOT_ERR_BAD_PARAM;
  enc->params = *params;
  mbot_encoder_reset(enc);
  return MBOT_OK;
}

void mbot_encoder_reset(mbot_encoder_t *enc) {
  if (enc == NULL) return;
  enc->last_ticks = 0;
  enc->has_last = false;
}

mbot_status_t mbot_encoder_update(mbot_encoder_t *enc, int32_t ticks, float dt_s, float *ds_m, float *speed_mps) {
  if (enc == NULL) return MBOT_ERR_NULL;
  if (!isfinite(dt_s) || !(dt_s > 0.0f)) return MBOT_ERR_BAD_DT;
  float ds = 0.0f;
  if (enc->has_last) {
    ds = mbot_encoder_ticks_to_m(&enc->params, mbot_encoder_tick_delta(enc->last_ticks, ticks));
  }
  const float v = ds / dt_s;
  /* ds is bounded (|delta| < 2^31 ticks), but a dt near the smallest float overflows v. */
  if (!isfinite(v)) return MBOT_ERR_BAD_DT;
  enc->last_ticks = ticks;
  enc->has_last = true;
  if (ds_m != NULL) *ds_m = ds;
  if (speed_mps != NULL) *speed_mps = v;
  return MBOT_OK;
}
