#include "mbot_app/calib_record.h"

#include <stdbool.h>
#include <stddef.h>

#include "mbot_app/bytes.h"
#include "mbot_app/crc32.h"

#define OFFSET_MAGIC 0u
#define OFFSET_VERSION 4u
#define OFFSET_LENGTH 6u
#define OFFSET_PAYLOAD 8u
#define OFFSET_CRC (OFFSET_PAYLOAD + MBOT_CALIB_RECORD_PAYLOAD_SIZE)

_Static_assert(OFFSET_CRC + 4u == MBOT_CALIB_RECORD_SIZE, "record layout and size disagree");

const char *mbot_calib_status_str(mbot_calib_status_t status) {
  switch (status) {
    case MBOT_CALIB_OK: return "ok";
    case MBOT_CALIB_BLANK: return "blank (never calibrated)";
    case MBOT_CALIB_BAD_MAGIC: return "not a calibration record";
    case MBOT_CALIB_BAD_VERSION: return "unsupported record version";
    case MBOT_CALIB_BAD_CRC: return "damaged record (CRC mismatch)";
    case MBOT_CALIB_INVALID_FIT: return "implausible fits";
    case MBOT_CALIB_NO_DEVICE: return "FRAM not responding";
  }
  return "unknown";
}

/* The eight floats in record order. */
static void fits_to_array(const mbot_calibration_t *c, float v[8]) {
  v[0] = c->left.forward.slope;
  v[1] = c->left.forward.intercept_mps;
  v[2] = c->left.backward.slope;
  v[3] = c->left.backward.intercept_mps;
  v[4] = c->right.forward.slope;
  v[5] = c->right.forward.intercept_mps;
  v[6] = c->right.backward.slope;
  v[7] = c->right.backward.intercept_mps;
}

static mbot_calibration_t fits_from_array(const float v[8]) {
  mbot_calibration_t c;
  c.left.forward.slope = v[0];
  c.left.forward.intercept_mps = v[1];
  c.left.backward.slope = v[2];
  c.left.backward.intercept_mps = v[3];
  c.right.forward.slope = v[4];
  c.right.forward.intercept_mps = v[5];
  c.right.backward.slope = v[6];
  c.right.backward.intercept_mps = v[7];
  return c;
}

void mbot_calib_record_encode(const mbot_calibration_t *calib, uint8_t out[MBOT_CALIB_RECORD_SIZE]) {
  float v[8];
  fits_to_array(calib, v);
  mbot_put_u32le(out + OFFSET_MAGIC, MBOT_CALIB_RECORD_MAGIC);
  mbot_put_u16le(out + OFFSET_VERSION, (uint16_t)MBOT_CALIB_RECORD_VERSION);
  mbot_put_u16le(out + OFFSET_LENGTH, (uint16_t)MBOT_CALIB_RECORD_PAYLOAD_SIZE);
  for (size_t i = 0; i < 8u; ++i) mbot_put_f32le(out + OFFSET_PAYLOAD + 4u * i, v[i]);
  mbot_put_u32le(out + OFFSET_CRC, mbot_crc32(out, OFFSET_CRC));
}

static bool all_bytes_are(const uint8_t *in, size_t n, uint8_t value) {
  for (size_t i = 0; i < n; ++i) {
    if (in[i] != value) return false;
  }
  return true;
}

mbot_calib_status_t mbot_calib_record_decode(const uint8_t in[MBOT_CALIB_RECORD_SIZE], mbot_calibration_t *calib) {
  if (all_bytes_are(in, MBOT_CALIB_RECORD_SIZE, 0xFFu) || all_bytes_are(in, MBOT_CALIB_RECORD_SIZE, 0x00u)) {
    return MBOT_CALIB_BLANK;
  }
  if (mbot_get_u32le(in + OFFSET_MAGIC) != MBOT_CALIB_RECORD_MAGIC) return MBOT_CALIB_BAD_MAGIC;
  if (mbot_get_u16le(in + OFFSET_VERSION) != MBOT_CALIB_RECORD_VERSION ||
      mbot_get_u16le(in + OFFSET_LENGTH) != MBOT_CALIB_RECORD_PAYLOAD_SIZE) {
    return MBOT_CALIB_BAD_VERSION;
  }
  if (mbot_get_u32le(in + OFFSET_CRC) != mbot_crc32(in, OFFSET_CRC)) return MBOT_CALIB_BAD_CRC;
  float v[8];
  for (size_t i = 0; i < 8u; ++i) v[i] = mbot_get_f32le(in + OFFSET_PAYLOAD + 4u * i);
  const mbot_calibration_t c = fits_from_array(v);
  if (!mbot_calibration_is_valid(&c)) return MBOT_CALIB_INVALID_FIT;
  *calib = c;
  return MBOT_CALIB_OK;
}
