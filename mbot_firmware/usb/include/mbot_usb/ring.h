/* A byte ring for one producer and one consumer (an interrupt handler on one side, the main loop
 * on the other): the producer writes only head, the consumer only tail; indices run freely and
 * are masked on use, so head - tail is the fill level. Capacity is a power of two. Nothing is
 * lost silently: a write that does not fit is refused whole and counted. */
#ifndef MBOT_USB_RING_H
#define MBOT_USB_RING_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_ring {
  uint8_t *buf;
  uint32_t mask; /* capacity - 1 */
  volatile uint32_t head;
  volatile uint32_t tail;
  volatile uint32_t refused_writes; /* writes refused for lack of room */
  volatile uint32_t refused_bytes;  /* the bytes of those writes */
} mbot_ring_t;

/* False (ring unusable) unless capacity is a power of two >= 2. */
bool mbot_ring_init(mbot_ring_t *r, uint8_t *storage, uint32_t capacity);

uint32_t mbot_ring_used(const mbot_ring_t *r);
uint32_t mbot_ring_free(const mbot_ring_t *r);

/* Appends all n bytes, or none (then counted as refused). */
bool mbot_ring_write(mbot_ring_t *r, const uint8_t *bytes, size_t n);

/* Moves up to cap bytes out; returns the count. */
size_t mbot_ring_read(mbot_ring_t *r, uint8_t *out, size_t cap);

/* Empties the ring (consumer side); the counters stay. */
void mbot_ring_clear(mbot_ring_t *r);

#ifdef __cplusplus
}
#endif

#endif
