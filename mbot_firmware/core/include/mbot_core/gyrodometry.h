/* Gyrodometry: J. Borenstein and L. Feng, "Gyrodometry: A New Method for Combining Data from
 * Gyros and Odometry in Mobile Robots", IEEE ICRA 1996.
 *
 * Odometry's heading is good except when a wheel slips or rides over a bump, which shows up as
 * a burst in the odometry heading change that the gyro does not see. Per update:
 *   delta = dtheta_gyro - dtheta_odometry
 *   dtheta = dtheta_gyro       if |delta| > threshold   (odometry is corrupted this interval)
 *            dtheta_odometry   otherwise                (gyro drift never accumulates)
 * The translation ds always comes from odometry. The paper's threshold is per sampling interval;
 * here it applies to the difference over one update (so it must be re-tuned with the update
 * rate). The default, 5 mrad per 10 ms update, is measured (params.h); the report's 0.109 rad
 * never fires at 100 Hz.
 * Addition to the paper: when both wheels moved less than min_motion_m the robot is taken to be
 * stationary and odometry's dtheta (~0) is used, so gyro bias does not turn a parked robot. */
#ifndef MBOT_CORE_GYRODOMETRY_H
#define MBOT_CORE_GYRODOMETRY_H

#include <stdbool.h>

#include "mbot_core/common.h"
#include "mbot_core/odometry.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_gyrodometry_params {
  float threshold_rad; /* per-update |gyro - odometry| heading change, > 0 */
  float min_motion_m;  /* stationary if |dsl| and |dsr| are both below this, >= 0 */
} mbot_gyrodometry_params_t;

typedef enum mbot_heading_source { MBOT_HEADING_FROM_ODOMETRY = 0, MBOT_HEADING_FROM_GYRO = 1 } mbot_heading_source_t;

mbot_gyrodometry_params_t mbot_gyrodometry_default_params(void);
bool mbot_gyrodometry_params_valid(const mbot_gyrodometry_params_t *params);

/* The heading change [rad] to use for one update, by the rule above. source may be NULL.
 * Refuses non-finite inputs and invalid params; outputs untouched then. */
mbot_status_t mbot_gyrodometry_select(const mbot_gyrodometry_params_t *params, float dsl_m, float dsr_m,
                                      float dtheta_odometry_rad, float dtheta_gyro_rad, float *dtheta_rad,
                                      mbot_heading_source_t *source);

/* One pose update from wheel travel [m] and the gyro's heading change [rad] over the same
 * interval; the pose is unchanged on refusal. source may be NULL. */
mbot_status_t mbot_gyrodometry_update(const mbot_gyrodometry_params_t *params, mbot_pose2_t *pose, float dsl_m,
                                      float dsr_m, float dtheta_gyro_rad, float wheel_base_m,
                                      mbot_heading_source_t *source);

#ifdef __cplusplus
}
#endif

#endif
