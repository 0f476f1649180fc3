/* Differential-drive kinematics between robot-frame velocity (v [m/s] forward, w [rad/s]
 * counter-clockwise) and wheel ground speeds [m/s], with b the track width [m]:
 *   vR = v + w b / 2,  vL = v - w b / 2;   v = (vR + vL) / 2,  w = (vR - vL) / b. */
#ifndef MBOT_CORE_KINEMATICS_H
#define MBOT_CORE_KINEMATICS_H

#include "mbot_core/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Refuse non-finite velocities (MBOT_ERR_NONFINITE) and a track width that is not finite and
 * > 0 (MBOT_ERR_BAD_PARAM); outputs untouched then. */
mbot_status_t mbot_body_to_wheels(float v_mps, float w_radps, float wheel_base_m, float *left_mps, float *right_mps);
mbot_status_t mbot_wheels_to_body(float left_mps, float right_mps, float wheel_base_m, float *v_mps, float *w_radps);

/* If either |wheel speed| exceeds max_wheel_mps, scales both by the same factor in (0, 1) so the
 * larger one equals max_wheel_mps: the path curvature w/v is kept, only the pace drops. Leaves
 * speeds within the limit unchanged. scale (may be NULL) receives the factor used (1 if none).
 * Refuses non-finite speeds and a limit that is not finite and > 0. */
mbot_status_t mbot_limit_wheel_speeds(float *left_mps, float *right_mps, float max_wheel_mps, float *scale);

#ifdef __cplusplus
}
#endif

#endif
