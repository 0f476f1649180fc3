#include "mbot_usb/ring.h"

bool mbot_ring_init(mbot_ring_t *r, uint8_t *storage, uint32_t capacity) {
  r->buf = storage;
  r->head = 0u;
  r->tail = 0u;
  r->refused_writes = 0u;
  r->refused_bytes = 0u;
  if (storage == NULL || capacity < 2u || (capacity & (capacity - 1u)) != 0u) {
    r->mask = 0u;
    r->buf = NULL;
    return false;
  }
  r->mask = capacity - 1u;
  return true;
}

uint32_t mbot_ring_used(const mbot_ring_t *r) { return r->head - r->tail; }

uint32_t mbot_ring_free(const mbot_ring_t *r) { return r->buf == NULL ? 0u : r->mask + 1u - (r->head - r->tail); }

bool mbot_ring_write(mbot_ring_t *r, const uint8_t *bytes, size_t n) {
  if (n > mbot_ring_free(r)) {
    r->refused_writes += 1u;
    r->refused_bytes += (uint32_t)n;
    return false;
  }
  uint32_t head = r->head;
  for (size_t i = 0; i < n; ++i) {
    r->buf[head & r->mask] = bytes[i];
    head += 1u;
  }
  r->head = head;
  return true;
}

size_t mbot_ring_read(mbot_ring_t *r, uint8_t *out, size_t cap) {
  size_t n = 0u;
  uint32_t tail = r->tail;
  const uint32_t head = r->head;
  while (n < cap && tail != head) {
    out[n++] = r->buf[tail & r->mask];
    tail += 1u;
  }
  r->tail = tail;
  return n;
}

void mbot_ring_clear(mbot_ring_t *r) { r->tail = r->head; }
