/* Frames of the host <-> firmware serial link, byte for byte as the public MBot stack frames them:
 *
 *   0xFF 0xFE len_lo len_hi cksum(len) topic_lo topic_hi payload[len] cksum(topic, payload)
 *
 * len (payload bytes) and topic (message id, topics.h) are little-endian uint16, split as
 * lo = x & 0xFF, hi = x >> 8 (the public encoder's `x % 255` corrupts every value from 255 up);
 * cksum(bytes) = 255 - (sum of the bytes mod 256). The payload is a message encoded by
 * messages.h. Portable C11: no heap, no stdio. */
#ifndef MBOT_PROTOCOL_FRAME_H
#define MBOT_PROTOCOL_FRAME_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_FRAME_SYNC0 0xFFu
#define MBOT_FRAME_SYNC1 0xFEu
/* sync (2), length (2), length checksum (1), topic (2) */
#define MBOT_FRAME_HEADER_BYTES 7u
/* header + the trailing payload checksum */
#define MBOT_FRAME_OVERHEAD_BYTES 8u
/* Largest payload a frame may carry; the parser rejects longer lengths right after the length
 * checksum, so its memory is bounded by MBOT_FRAME_MAX_BYTES. Every message of this protocol is
 * far shorter (MBOT_MSG_MAX_PAYLOAD_BYTES); the headroom is for future variable-size messages. */
#define MBOT_FRAME_MAX_PAYLOAD_BYTES 512u
#define MBOT_FRAME_BYTES(payload_bytes) ((payload_bytes) + MBOT_FRAME_OVERHEAD_BYTES)
#define MBOT_FRAME_MAX_BYTES MBOT_FRAME_BYTES(MBOT_FRAME_MAX_PAYLOAD_BYTES)

/* 255 - (sum of bytes[0..n) mod 256); bytes may be NULL when n is 0. */
uint8_t mbot_frame_checksum(const uint8_t *bytes, size_t n);

/* Writes one frame of payload[0..payload_len) under topic to out and returns its length,
 * MBOT_FRAME_BYTES(payload_len). Returns 0 and writes nothing if out is NULL, payload is NULL
 * with payload_len > 0, payload_len > MBOT_FRAME_MAX_PAYLOAD_BYTES, or out_cap is too small.
 * payload may overlap out; in particular it may already sit at out + MBOT_FRAME_HEADER_BYTES
 * (in-place framing, so a sender needs one buffer, not two). */
size_t mbot_frame_encode(uint16_t topic, const uint8_t *payload, size_t payload_len, uint8_t *out, size_t out_cap);

#ifdef __cplusplus
}
#endif

#endif
