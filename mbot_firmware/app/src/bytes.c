#include "mbot_app/bytes.h"

#include <string.h>

void mbot_put_u16le(uint8_t *out, uint16_t v) {
  out[0] = (uint8_t)(v & 0xFFu);
  out[1] = (uint8_t)(v >> 8);
}

void mbot_put_u32le(uint8_t *out, uint32_t v) {
  out[0] = (uint8_t)(v & 0xFFu);
  out[1] = (uint8_t)((v >> 8) & 0xFFu);
  out[2] = (uint8_t)((v >> 16) & 0xFFu);
  out[3] = (uint8_t)(v >> 24);
}

void mbot_put_f32le(uint8_t *out, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  mbot_put_u32le(out, bits);
}

uint16_t mbot_get_u16le(const uint8_t *in) { return (uint16_t)((uint16_t)in[0] | (uint16_t)((uint16_t)in[1] << 8)); }

uint32_t mbot_get_u32le(const uint8_t *in) {
  return (uint32_t)in[0] | ((uint32_t)in[1] << 8) | ((uint32_t)in[2] << 16) | ((uint32_t)in[3] << 24);
}

float mbot_get_f32le(const uint8_t *in) {
  const uint32_t bits = mbot_get_u32le(in);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}
