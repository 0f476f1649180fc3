#include "mbot_protocol/frame.h"

#include <string.h>

uint8_t mbot_frame_checksum(const uint8_t *bytes, size_t n) {
  uint8_t sum = 0;
  for (size_t i = 0; i < n; ++i) sum = (uint8_t)(sum + bytes[i]);
  return (uint8_t)(255u - sum);
}

size_t mbot_frame_encode(uint16_t topic, const uint8_t *payload, size_t payload_len, uint8_t *out, size_t out_cap) {
  if (out == NULL || (payload == NULL && payload_len > 0u)) return 0;
  if (payload_len > MBOT_FRAME_MAX_PAYLOAD_BYTES) return 0;
  const size_t frame_len = MBOT_FRAME_BYTES(payload_len);
  if (out_cap < frame_len) return 0;

  /* Payload first: it may overlap the header bytes about to be written. */
  if (payload_len > 0u) memmove(out + MBOT_FRAME_HEADER_BYTES, payload, payload_len);
  out[0] = MBOT_FRAME_SYNC0;
  out[1] = MBOT_FRAME_SYNC1;
  out[2] = (uint8_t)(payload_len & 0xFFu);
  out[3] = (uint8_t)(payload_len >> 8);
  out[4] = mbot_frame_checksum(out + 2, 2);
  out[5] = (uint8_t)(topic & 0xFFu);
  out[6] = (uint8_t)(topic >> 8);
  /* topic and payload are contiguous from out + 5 */
  out[frame_len - 1u] = mbot_frame_checksum(out + 5, 2u + payload_len);
  return frame_len;
}
