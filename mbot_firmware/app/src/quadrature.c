#include "mbot_app/quadrature.h"

/* Indexed by (previous state << 2) | new state; 2 marks a two-step jump. */
static const int8_t k_step[16] = {
    /* from 00 */ 0,  +1, -1, 2,
    /* from 01 */ -1, 0,  2,  +1,
    /* from 10 */ +1, 2,  0,  -1,
    /* from 11 */ 2,  -1, +1, 0,
};

static uint8_t state_of(uint32_t a, uint32_t b) { return (uint8_t)(((a != 0u) ? 2u : 0u) | ((b != 0u) ? 1u : 0u)); }

void mbot_quadrature_init(mbot_quadrature_t *q, uint32_t a, uint32_t b) {
  q->state = state_of(a, b);
  q->count = 0;
  q->errors = 0u;
}

void mbot_quadrature_update(mbot_quadrature_t *q, uint32_t a, uint32_t b) {
  const uint8_t next = state_of(a, b);
  const int8_t step = k_step[(q->state << 2) | next];
  q->state = next;
  if (step == 2) {
    q->errors += 1u;
    return;
  }
  /* Free-running modulo 2^32: the sum is formed unsigned (defined wrap) and converted back, which
   * GCC defines as reduction modulo 2^32 (the one implementation-defined step). */
  q->count = (int32_t)((uint32_t)q->count + (uint32_t)(int32_t)step);
}
