#include "mbot_core/kinematics.h"

#include <math.h>
#include <stddef.h>

static int base_ok(float b) { return isfinite(b) && b > 0.0f; }

mbot_status_t mbot_body_to_wheels(float v_mps, float w_radps, float wheel_base_m, float *left_mps, float *right_mps) {
  if (left_mps == NULL || right_mps == NULL) return MBOT_ERR_NULL;
  if (!base_ok(wheel_base_m)) return MBOT_ERR_BAD_PARAM;
  if (!isfinite(v_mps) || !isfinite(w_radps)) return MBOT_ERR_NONFINITE;
  const float half = 0.5f * w_radps * wheel_base_m;
  const float l = v_mps - half;
  const float r = v_mps + half;
  if (!isfinite(l) || !isfinite(r)) return MBOT_ERR_NONFINITE;
  *left_mps = l;
  *right_mps = r;
  return MBOT_OK;
}

mbot_status_t mbot_wheels_to_body(float left_mps, float right_mps, float wheel_base_m, float *v_mps, float *w_radps) {
  if (v_mps == NULL || w_radps == NULL) return MBOT_ERR_NULL;
  if (!base_ok(wheel_base_m)) return MBOT_ERR_BAD_PARAM;
  if (!isfinite(left_mps) || !isfinite(right_mps)) return MBOT_ERR_NONFINITE;
  const float v = 0.5f * left_mps + 0.5f * right_mps;
  const float w = (right_mps - left_mps) / wheel_base_m;
  if (!isfinite(v) || !isfinite(w)) return MBOT_ERR_NONFINITE;
  *v_mps = v;
  *w_radps = w;
  return MBOT_OK;
}

mbot_status_t mbot_limit_wheel_speeds(float *left_mps, float *right_mps, float max_wheel_mps, float *scale) {
  if (left_mps == NULL || right_mps == NULL) return MBOT_ERR_NULL;
  if (!isfinite(max_wheel_mps) || !(max_wheel_mps > 0.0f)) return MBOT_ERR_BAD_PARAM;
  if (!isfinite(*left_mps) || !isfinite(*right_mps)) return MBOT_ERR_NONFINITE;
  const float peak = fmaxf(fabsf(*left_mps), fabsf(*right_mps));
  float k = 1.0f;
  if (peak > max_wheel_mps) {
    k = max_wheel_mps / peak;
    *left_mps *= k;
    *right_mps *= k;
  }
  if (scale != NULL) *scale = k;
  return MBOT_OK;
}
