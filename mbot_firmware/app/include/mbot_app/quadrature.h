/* x4 quadrature decoding: every edge of A and of B is one count. The state is the 2-bit value
 * (A << 1) | B; between two observed states the count changes by
 *   +1 along 00 -> 01 -> 11 -> 10 -> 00 (B changes first, then A),
 *   -1 for the reverse order,
 *    0 with no change, and 0 plus an error for a jump of two steps (an edge was missed: the
 *      direction is unknowable, so nothing is counted).
 * Which physical direction is "forward" is fixed later by the encoder polarity
 * (mbot_core/encoder.h). */
#ifndef MBOT_APP_QUADRATURE_H
#define MBOT_APP_QUADRATURE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_quadrature {
  uint8_t state;   /* last (A << 1) | B */
  int32_t count;   /* free-running, wraps modulo 2^32 (mbot_encoder_tick_delta handles it) */
  uint32_t errors; /* two-step jumps seen */
} mbot_quadrature_t;

void mbot_quadrature_init(mbot_quadrature_t *q, uint32_t a, uint32_t b);

/* Feeds the current levels of A and B (any non-zero value is high). */
void mbot_quadrature_update(mbot_quadrature_t *q, uint32_t a, uint32_t b);

#ifdef __cplusplus
}
#endif

#endif
