#include "mbot_core/odometry.h"

#include <math.h>
#include <stddef.h>

float mbot_wrap_angle(float angle_rad) {
  if (!isfinite(angle_rad)) return NAN;
  /* remainderf is exact and lands in [-pi, pi]; move the -pi end to +pi. The float constants
   * straddle true pi by < 1e-7, so fix up both ends. */
  float a = remainderf(angle_rad, MBOT_TWO_PI_F);
  if (a <= -MBOT_PI_F) a += MBOT_TWO_PI_F;
  if (a > MBOT_PI_F) a -= MBOT_TWO_PI_F;
  return a;
}

mbot_status_t mbot_odometry_increment(float dsl_m, float dsr_m, float wheel_base_m, float *ds_m, float *dtheta_rad) {
  if (ds_m == NULL || dtheta_rad == NULL) return MBOT_ERR_NULL;
  if (!isfinite(wheel_base_m) || !(wheel_base_m > 0.0f)) return MBOT_ERR_BAD_PARAM;
  if (!isfinite(dsl_m) || !isfinite(dsr_m)) return MBOT_ERR_NONFINITE;
  const float ds = 0.5f * (dsl_m + dsr_m);
  const float dtheta = (dsr_m - dsl_m) / wheel_base_m;
  if (!isfinite(ds) || !isfinite(dtheta)) return MBOT_ERR_NONFINITE;
  *ds_m = ds;
  *dtheta_rad = dtheta;
  return MBOT_OK;
}

mbot_status_t mbot_pose_integrate(mbot_pose2_t *pose, float ds_m, float dtheta_rad) {
  if (pose == NULL) return MBOT_ERR_NULL;
  if (!isfinite(ds_m) || !isfinite(dtheta_rad) || !isfinite(pose->x_m) || !isfinite(pose->y_m) ||
      !isfinite(pose->theta_rad)) {
    return MBOT_ERR_NONFINITE;
  }
  const float heading = pose->theta_rad + 0.5f * dtheta_rad;
  const float x = pose->x_m + ds_m * cosf(heading);
  const float y = pose->y_m + ds_m * sinf(heading);
  const float theta = mbot_wrap_angle(pose->theta_rad + dtheta_rad);
  if (!isfinite(x) || !isfinite(y) || !isfinite(theta)) return MBOT_ERR_NONFINITE;
  pose->x_m = x;
  pose->y_m = y;
  pose->theta_rad = theta;
  return MBOT_OK;
}

mbot_status_t mbot_odometry_update(mbot_pose2_t *pose, float dsl_m, float dsr_m, float wheel_base_m) {
  float ds = 0.0f;
  float dtheta = 0.0f;
  const mbot_status_t st = mbot_odometry_increment(dsl_m, dsr_m, wheel_base_m, &ds, &dtheta);
  if (st != MBOT_OK) return st;
  return mbot_pose_integrate(pose, ds, dtheta);
}
