#include "mbot_usb/bulk.h"

void mbot_usb_bulk_reset(mbot_usb_bulk_t *b, uint8_t buffers) {
  b->buffers = buffers >= 2u ? 2u : 1u;
  b->next_arm = 0u;
  b->next_done = 0u;
  b->armed = 0u;
  b->next_pid = 0u;
  b->last_full = false;
}

bool mbot_usb_bulk_can_arm(const mbot_usb_bulk_t *b) { return b->armed < b->buffers; }

bool mbot_usb_bulk_arm(mbot_usb_bulk_t *b, uint16_t len, uint8_t *buffer, uint8_t *pid) {
  if (!mbot_usb_bulk_can_arm(b)) return false;
  *buffer = b->next_arm;
  *pid = b->next_pid;
  b->next_arm = (uint8_t)((b->next_arm + 1u) % b->buffers);
  b->next_pid ^= 1u;
  b->armed += 1u;
  b->last_full = len >= 64u; /* the full-speed bulk packet size */
  return true;
}

int mbot_usb_bulk_take_done(mbot_usb_bulk_t *b, uint8_t available_bits) {
  if (b->armed == 0u) return -1;
  if ((available_bits & (1u << b->next_done)) != 0u) return -1;
  const int done = b->next_done;
  b->next_done = (uint8_t)((b->next_done + 1u) % b->buffers);
  b->armed -= 1u;
  return done;
}

bool mbot_usb_bulk_in_plan(const mbot_usb_bulk_t *b, uint32_t queued, uint16_t max_packet, uint16_t *len) {
  if (!mbot_usb_bulk_can_arm(b)) return false;
  if (queued > 0u) {
    *len = queued > max_packet ? max_packet : (uint16_t)queued;
    return true;
  }
  if (b->last_full) {
    *len = 0u;
    return true;
  }
  return false;
}

bool mbot_usb_bulk_out_may_arm(const mbot_usb_bulk_t *b, uint32_t ring_free, uint16_t max_packet) {
  return mbot_usb_bulk_can_arm(b) && ring_free >= (uint32_t)max_packet * (b->armed + 1u);
}
