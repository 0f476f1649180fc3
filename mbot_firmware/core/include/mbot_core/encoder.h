/* Encoder ticks to wheel displacement [m] and speed [m/s].
 *
 * Counters are read as free-running int32 (or int64) counts and differenced modulo 2^32 (2^64),
 * so a counter that wraps between two reads still gives the right signed delta as long as the
 * wheel moved fewer than 2^31 ticks in between (at 1560 ticks/rev, ~5.6e5 km). A 64-bit counter
 * may also be passed through the 32-bit API as its low 32 bits. */
#ifndef MBOT_CORE_ENCODER_H
#define MBOT_CORE_ENCODER_H

#include <stdbool.h>
#include <stdint.h>

#include "mbot_core/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_encoder_params {
  int32_t ticks_per_rev; /* per wheel revolution = gear ratio x counts per motor rev, > 0 */
  float wheel_radius_m;  /* > 0 */
  int32_t polarity;      /* +1, or -1 for a motor/encoder wired backwards */
} mbot_encoder_params_t;

typedef struct mbot_encoder {
  mbot_encoder_params_t params;
  int32_t last_ticks;
  bool has_last; /* false until the first count after init/reset */
} mbot_encoder_t;

/* MBot Classic: 78 x 20 ticks per wheel revolution, radius 0.04183 m, polarity +1. */
mbot_encoder_params_t mbot_encoder_default_params(void);
bool mbot_encoder_params_valid(const mbot_encoder_params_t *params);

/* now - prev modulo 2^32 (2^64), as the signed value nearest zero. Exact for any inputs. */
int32_t mbot_encoder_tick_delta(int32_t prev_ticks, int32_t now_ticks);
int64_t mbot_encoder_tick_delta64(int64_t prev_ticks, int64_t now_ticks);

/* Signed wheel travel [m] for a tick delta, polarity applied: ticks * polarity * 2 pi r / N. */
float mbot_encoder_ticks_to_m(const mbot_encoder_params_t *params, int32_t delta_ticks);

mbot_status_t mbot_encoder_init(mbot_encoder_t *enc, const mbot_encoder_params_t *params);

/* Forgets the last count; the next update reports zero motion and re-seeds. */
void mbot_encoder_reset(mbot_encoder_t *enc);

/* Feeds the counter's current value, read dt_s [s] after the previous one. Writes the wheel
 * travel [m] and mean speed [m/s] since that read (0 and 0 on the first call after init/reset).
 * Refuses a dt not finite and > 0 (MBOT_ERR_BAD_DT) without consuming the count. ds_m and
 * speed_mps may be NULL. */
mbot_status_t mbot_encoder_update(mbot_encoder_t *enc, int32_t ticks, float dt_s, float *ds_m, float *speed_mps);

#ifdef __cplusplus
}
#endif

#endif
