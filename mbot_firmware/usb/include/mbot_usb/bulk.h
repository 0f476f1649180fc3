/* Book-keeping of one bulk endpoint with one or two packet buffers (RP2040 datasheet 4.1.2.5,
 * "double buffering"): the controller uses the buffers alternately, starting with buffer 0
 * after the endpoint is (re)configured, and completes them in that order; each packet carries
 * the next DATA0/DATA1 PID. This state machine decides which buffer the next packet goes into,
 * with which PID, and which buffer the controller has finished, from the buffers' AVAILABLE bits
 * (a buffer handed over has AVAILABLE set until the controller is done with it). Pure logic; the
 * board layer reads and writes the buffer control registers.
 *
 * IN (device -> host): a packet of 64 bytes that empties the queue is followed by a zero-length
 * packet, so a host read of more than one packet ends there (USB 2.0 5.8.3).
 * OUT (host -> device): a buffer is handed over only while the receive ring has room for it and
 * for every buffer already handed over, so a completed packet always fits: when the loop reads
 * too slowly the endpoint NAKs (the host retries later) instead of data being dropped. */
#ifndef MBOT_USB_BULK_H
#define MBOT_USB_BULK_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_usb_bulk {
  uint8_t buffers;   /* 1 or 2 */
  uint8_t next_arm;  /* buffer the next packet goes into */
  uint8_t next_done; /* buffer the controller completes next */
  uint8_t armed;     /* buffers handed to the controller */
  uint8_t next_pid;  /* 0 = DATA0, 1 = DATA1 */
  bool last_full;    /* IN: the last packet armed was a full one (64 bytes, full speed bulk) */
} mbot_usb_bulk_t;

/* Endpoint (re)configured, bus reset or halt cleared: nothing armed, buffer 0 next, DATA0.
 * buffers is clamped to 1..2. */
void mbot_usb_bulk_reset(mbot_usb_bulk_t *b, uint8_t buffers);

bool mbot_usb_bulk_can_arm(const mbot_usb_bulk_t *b);

/* Claims the next buffer for a packet of len bytes: its index and PID. False if both are out. */
bool mbot_usb_bulk_arm(mbot_usb_bulk_t *b, uint16_t len, uint8_t *buffer, uint8_t *pid);

/* available_bits: bit i set while buffer i's AVAILABLE bit is still set. Returns the buffer the
 * controller completed next in its order (and releases it), or -1 if it has not completed it. */
int mbot_usb_bulk_take_done(mbot_usb_bulk_t *b, uint8_t available_bits);

/* IN: whether to arm a packet now with queued bytes waiting, and its length (<= max_packet; 0
 * for the zero-length packet after a full one). */
bool mbot_usb_bulk_in_plan(const mbot_usb_bulk_t *b, uint32_t queued, uint16_t max_packet, uint16_t *len);

/* OUT: whether one more buffer may be handed over with ring_free bytes free in the receive ring. */
bool mbot_usb_bulk_out_may_arm(const mbot_usb_bulk_t *b, uint32_t ring_free, uint16_t max_packet);

#ifdef __cplusplus
}
#endif

#endif
