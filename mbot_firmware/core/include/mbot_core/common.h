/* Status codes and constants shared by the portable firmware core.
 *
 * The core is C11, float-only (the RP2040 has no FPU), heap-free and has no hidden global state.
 * Every function that can refuse its input returns an mbot_status_t and, when it refuses, leaves
 * every state and output it was given untouched unless its header says otherwise. */
#ifndef MBOT_CORE_COMMON_H
#define MBOT_CORE_COMMON_H

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_PI_F 3.14159265358979f
#define MBOT_TWO_PI_F 6.28318530717959f

typedef enum mbot_status {
  MBOT_OK = 0,
  MBOT_ERR_NULL = 1,            /* a required pointer was NULL */
  MBOT_ERR_NONFINITE = 2,       /* an input was NaN or infinite */
  MBOT_ERR_BAD_DT = 3,          /* dt_s was not a finite number > 0 */
  MBOT_ERR_BAD_PARAM = 4,       /* a parameter failed its documented range check */
  MBOT_ERR_TOO_FEW_SAMPLES = 5, /* a fit had fewer usable samples than required */
  MBOT_ERR_DEGENERATE = 6       /* a fit's usable samples had no spread in duty */
} mbot_status_t;

/* Short constant English name of a status, e.g. "non-finite input"; never NULL. */
const char *mbot_status_str(mbot_status_t status);

#ifdef __cplusplus
}
#endif

#endif
