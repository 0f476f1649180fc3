/* Differential-drive dead reckoning from wheel travel, midpoint (second-order Runge-Kutta)
 * integration:
 *   ds = (dsl + dsr) / 2,  dtheta = (dsr - dsl) / b,
 *   x += ds cos(theta + dtheta/2),  y += ds sin(theta + dtheta/2),  theta += dtheta,
 * with b the track width (MBOT_CLASSIC_WHEEL_BASE_M) and theta wrapped to (-pi, pi].
 * Pose frame: x forward at theta = 0, y left, theta counter-clockwise. */
#ifndef MBOT_CORE_ODOMETRY_H
#define MBOT_CORE_ODOMETRY_H

#include "mbot_core/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_pose2 {
  float x_m;
  float y_m;
  float theta_rad; /* in (-pi, pi] */
} mbot_pose2_t;

/* Angle [rad] wrapped to (-pi, pi]; NaN for non-finite input. */
float mbot_wrap_angle(float angle_rad);

/* Robot-frame increment (ds [m], dtheta [rad]) from left/right wheel travel [m]. Refuses
 * non-finite travel and a track width that is not finite and > 0. */
mbot_status_t mbot_odometry_increment(float dsl_m, float dsr_m, float wheel_base_m, float *ds_m, float *dtheta_rad);

/* Applies one increment to the pose (midpoint rule above). Refuses non-finite input or pose. */
mbot_status_t mbot_pose_integrate(mbot_pose2_t *pose, float ds_m, float dtheta_rad);

/* mbot_odometry_increment then mbot_pose_integrate; the pose is unchanged on refusal. */
mbot_status_t mbot_odometry_update(mbot_pose2_t *pose, float dsl_m, float dsr_m, float wheel_base_m);

#ifdef __cplusplus
}
#endif

#endif
