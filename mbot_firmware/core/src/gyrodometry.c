#include "mbot_core/gyrodometry.h"

#include <math.h>
#include <stddef.h>

#include "mbot_core/params.h"

mbot_gyrodometry_params_t mbot_gyrodometry_default_params(void) {
  mbot_gyrodometry_params_t p;
  p.threshold_rad = MBOT_GYRODOMETRY_THRESHOLD_RAD;
  p.min_motion_m = MBOT_GYRODOMETRY_MIN_MOTION_M;
  return p;
}

bool mbot_gyrodometry_params_valid(const mbot_gyrodometry_params_t *p) {
  return p != NULL && isfinite(p->threshold_rad) && p->threshold_rad > 0.0f && isfinite(p->min_motion_m) &&
         p->min_motion_m >= 0.0f;
}

mbot_status_t mbot_gyrodometry_select(const mbot_gyrodometry_params_t *params, float dsl_m, float dsr_m,
                                      float dtheta_odometry_rad, float dtheta_gyro_rad, float *dtheta_rad,
                                      mbot_heading_source_t *source) {
  if (params == NULL || dtheta_rad == NULL) return MBOT_ERR_NULL;
  if (!mbot_gyrodometry_params_valid(params)) return MBOT_ERR_BAD_PARAM;
  if (!isfinite(dsl_m) || !isfinite(dsr_m) || !isfinite(dtheta_odometry_rad) || !isfinite(dtheta_gyro_rad)) {
    return MBOT_ERR_NONFINITE;
  }
  const bool stationary = fabsf(dsl_m) < params->min_motion_m && fabsf(dsr_m) < params->min_motion_m;
  const bool use_gyro = !stationary && fabsf(dtheta_gyro_rad - dtheta_odometry_rad) > params->threshold_rad;
  *dtheta_rad = use_gyro ? dtheta_gyro_rad : dtheta_odometry_rad;
  if (source != NULL) *source = use_gyro ? MBOT_HEADING_FROM_GYRO : MBOT_HEADING_FROM_ODOMETRY;
  return MBOT_OK;
}

mbot_status_t mbot_gyrodometry_update(const mbot_gyrodometry_params_t *params, mbot_pose2_t *pose, float dsl_m,
                                      float dsr_m, float dtheta_gyro_rad, float wheel_base_m,
                                      mbot_heading_source_t *source) {
  if (pose == NULL) return MBOT_ERR_NULL;
  float ds = 0.0f;
  float dtheta_odo = 0.0f;
  mbot_status_t st = mbot_odometry_increment(dsl_m, dsr_m, wheel_base_m, &ds, &dtheta_odo);
  if (st != MBOT_OK) return st;
  float dtheta = 0.0f;
  mbot_heading_source_t src = MBOT_HEADING_FROM_ODOMETRY;
  st = mbot_gyrodometry_select(params, dsl_m, dsr_m, dtheta_odo, dtheta_gyro_rad, &dtheta, &src);
  if (st != MBOT_OK) return st;
  st = mbot_pose_integrate(pose, ds, dtheta);
  if (st != MBOT_OK) return st;
  if (source != NULL) *source = src;
  return MBOT_OK;
}
