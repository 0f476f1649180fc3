#include "mbot_app/bhi160b_protocol.h"

#define PATCH_ROM_FLAG_SHIFT 11u
#define PATCH_ROM_FLAG_MASK 0x3u
#define STANDARD_GRAVITY_MPS2 9.80665f
#define RAD_PER_DEG 0.0174532925199433f
#define INT16_FULL_SCALE 32768.0f

static uint16_t le16(const uint8_t *p) { return (uint16_t)(p[0] | ((uint16_t)p[1] << 8)); }

static uint32_t le32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

mbot_bhi160b_patch_status_t mbot_bhi160b_patch_parse(const uint8_t *image, size_t len, mbot_bhi160b_patch_t *out) {
  if (image == NULL || len == 0u) return MBOT_BHI160B_PATCH_EMPTY;
  if (len < MBOT_BHI160B_PATCH_HEADER_BYTES + 4u) return MBOT_BHI160B_PATCH_TOO_SHORT;
  if (image[0] != MBOT_BHI160B_PATCH_MAGIC0 || image[1] != MBOT_BHI160B_PATCH_MAGIC1) {
    return MBOT_BHI160B_PATCH_BAD_MAGIC;
  }
  const size_t payload = len - MBOT_BHI160B_PATCH_HEADER_BYTES;
  if (payload % 4u != 0u) return MBOT_BHI160B_PATCH_BAD_LENGTH;
  const uint16_t flags = le16(image + 2);
  uint16_t rom = 0u;
  switch ((flags >> PATCH_ROM_FLAG_SHIFT) & PATCH_ROM_FLAG_MASK) {
    case 0u: rom = 0u; break;
    case 1u: rom = MBOT_BHI160B_ROM_DI01; break;
    case 3u: rom = MBOT_BHI160B_ROM_DI03; break;
    default: return MBOT_BHI160B_PATCH_UNSUPPORTED_ROM;
  }
  if (out != NULL) {
    out->payload = image + MBOT_BHI160B_PATCH_HEADER_BYTES;
    out->payload_bytes = payload;
    out->crc = le32(image + 4);
    out->flags = flags;
    out->expected_rom = rom;
  }
  return MBOT_BHI160B_PATCH_OK;
}

const char *mbot_bhi160b_patch_status_str(mbot_bhi160b_patch_status_t status) {
  switch (status) {
    case MBOT_BHI160B_PATCH_OK: return "ok";
    case MBOT_BHI160B_PATCH_EMPTY: return "no patch";
    case MBOT_BHI160B_PATCH_TOO_SHORT: return "too short";
    case MBOT_BHI160B_PATCH_BAD_MAGIC: return "bad magic (not 2A 65)";
    case MBOT_BHI160B_PATCH_BAD_LENGTH: return "payload not a multiple of 4 bytes";
    case MBOT_BHI160B_PATCH_UNSUPPORTED_ROM: return "built for an unsupported ROM (DI02)";
  }
  return "unknown patch status";
}

size_t mbot_bhi160b_patch_bus_bytes(const mbot_bhi160b_patch_t *patch, size_t offset, uint8_t *out, size_t cap) {
  if (patch == NULL || out == NULL || offset % 4u != 0u || offset >= patch->payload_bytes) {
    return 0u;
  }
  size_t n = patch->payload_bytes - offset;
  if (n > cap) n = cap;
  n -= n % 4u;
  for (size_t w = 0; w < n; w += 4u) {
    const uint8_t *src = patch->payload + offset + w;
    out[w] = src[3];
    out[w + 1u] = src[2];
    out[w + 2u] = src[1];
    out[w + 3u] = src[0];
  }
  return n;
}

size_t mbot_bhi160b_event_bytes(uint8_t id) {
  switch (id) {
    case MBOT_BHI160B_ID_PADDING: return 1u;
    case MBOT_BHI160B_ID_DEBUG: return 14u;
    case MBOT_BHI160B_ID_TIMESTAMP_LSW:
    case MBOT_BHI160B_ID_TIMESTAMP_MSW:
    case MBOT_BHI160B_ID_TIMESTAMP_LSW_WAKEUP:
    case MBOT_BHI160B_ID_TIMESTAMP_MSW_WAKEUP: return 3u;
    case MBOT_BHI160B_ID_META:
    case MBOT_BHI160B_ID_META_WAKEUP: return 4u;
    default: break;
  }
  const uint8_t base = (id >= MBOT_BHI160B_ID_WAKEUP_OFFSET && id < 2u * MBOT_BHI160B_ID_WAKEUP_OFFSET)
                           ? (uint8_t)(id - MBOT_BHI160B_ID_WAKEUP_OFFSET)
                           : id;
  switch (base) {
    case 1u:
    case 2u:
    case 3u:
    case 4u:
    case 9u:
    case 10u: return 8u; /* vectors */
    case 11u:
    case 15u:
    case 20u: return 11u; /* quaternions */
    case 14u:
    case 16u: return 14u; /* uncalibrated */
    default: return 0u;
  }
}

static void add_vector(int32_t sum[3], uint32_t *count, const uint8_t *event) {
  for (size_t i = 0; i < 3u; ++i) sum[i] += (int16_t)le16(event + 1u + 2u * i);
  *count += 1u;
}

mbot_bhi160b_parse_end_t mbot_bhi160b_parse(const uint8_t *bytes, size_t n, mbot_bhi160b_events_t *ev,
                                            size_t *consumed) {
  size_t at = 0u;
  mbot_bhi160b_parse_end_t end = MBOT_BHI160B_PARSE_ALL;
  while (at < n) {
    const uint8_t id = bytes[at];
    const size_t size = mbot_bhi160b_event_bytes(id);
    if (size == 0u) {
      end = MBOT_BHI160B_PARSE_UNKNOWN_ID;
      break;
    }
    if (n - at < size) {
      end = MBOT_BHI160B_PARSE_INCOMPLETE;
      break;
    }
    const uint8_t *e = bytes + at;
    if (id == MBOT_BHI160B_ID_PADDING) {
      ev->padding_bytes += 1u;
    } else if (id == MBOT_BHI160B_ID_GYRO || id == MBOT_BHI160B_ID_GYRO + MBOT_BHI160B_ID_WAKEUP_OFFSET) {
      add_vector(ev->gyro_sum, &ev->gyro_count, e);
    } else if (id == MBOT_BHI160B_ID_ACCEL || id == MBOT_BHI160B_ID_ACCEL + MBOT_BHI160B_ID_WAKEUP_OFFSET) {
      add_vector(ev->accel_sum, &ev->accel_count, e);
    } else if (id == MBOT_BHI160B_ID_META || id == MBOT_BHI160B_ID_META_WAKEUP) {
      ev->meta_events += 1u;
      if (e[1] == MBOT_BHI160B_META_FIFO_OVERFLOW) ev->fifo_overflows += 1u;
      if (e[1] == MBOT_BHI160B_META_INITIALIZED) ev->initialized += 1u;
    } else if (size == 3u) {
      ev->timestamp_events += 1u;
    } else {
      ev->other_events += 1u;
    }
    at += size;
  }
  if (consumed != NULL) *consumed = at;
  return end;
}

float mbot_bhi160b_accel_mps2(float raw, uint16_t range_g) {
  return raw * ((float)range_g * STANDARD_GRAVITY_MPS2 / INT16_FULL_SCALE);
}

float mbot_bhi160b_gyro_radps(float raw, uint16_t range_dps) {
  return raw * ((float)range_dps * RAD_PER_DEG / INT16_FULL_SCALE);
}
