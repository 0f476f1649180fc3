/* The calibration record kept in the MBot's FRAM (MB85RC04V, 512 bytes), at byte address
 * MBOT_CALIB_RECORD_FRAM_ADDR. Layout, all little-endian, MBOT_CALIB_RECORD_SIZE bytes:
 *
 *   offset size field
 *        0    4 magic    0x4C43424D (the bytes 'M' 'B' 'C' 'L')
 *        4    2 version  MBOT_CALIB_RECORD_VERSION
 *        6    2 length   payload bytes that follow (32)
 *        8   32 payload  left.forward.slope, left.forward.intercept_mps,
 *                        left.backward.slope, left.backward.intercept_mps,
 *                        right.forward.slope, ..., right.backward.intercept_mps   (8 x float32)
 *       40    4 crc      CRC-32/MPEG-2 (mbot_app/crc32.h) of bytes 0..39
 *
 * Units and fit convention are mbot_core/calibration.h's: speed [m/s] = slope * duty + intercept.
 * A record is accepted only if magic, version, length and CRC match AND the fits pass
 * mbot_calibration_is_valid; anything else is reported as a distinct status so a user can tell a
 * blank FRAM from a damaged one. */
#ifndef MBOT_APP_CALIB_RECORD_H
#define MBOT_APP_CALIB_RECORD_H

#include <stdint.h>

#include "mbot_core/calibration.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_CALIB_RECORD_MAGIC 0x4C43424Du
#define MBOT_CALIB_RECORD_VERSION 1u
#define MBOT_CALIB_RECORD_PAYLOAD_SIZE 32u
#define MBOT_CALIB_RECORD_SIZE 44u
#define MBOT_CALIB_RECORD_FRAM_ADDR 0x000u

/* Why a stored calibration was or was not loaded; the value is reported in the status message. */
typedef enum mbot_calib_status {
  MBOT_CALIB_OK = 0,          /* record valid, fits loaded */
  MBOT_CALIB_BLANK = 1,       /* every byte 0xFF or every byte 0x00: never calibrated */
  MBOT_CALIB_BAD_MAGIC = 2,   /* not a calibration record */
  MBOT_CALIB_BAD_VERSION = 3, /* a record of another format version or length */
  MBOT_CALIB_BAD_CRC = 4,     /* damaged record */
  MBOT_CALIB_INVALID_FIT = 5, /* intact record whose fits fail mbot_calibration_is_valid */
  MBOT_CALIB_NO_DEVICE = 6    /* the FRAM did not answer on I2C (set by the board layer) */
} mbot_calib_status_t;

/* Short constant English name, e.g. "blank (never calibrated)"; never NULL. */
const char *mbot_calib_status_str(mbot_calib_status_t status);

/* Writes the record for calib into out[MBOT_CALIB_RECORD_SIZE]. Does not check validity: the
 * calibration mode only stores fits that passed mbot_calibration_is_valid. */
void mbot_calib_record_encode(const mbot_calibration_t *calib, uint8_t out[MBOT_CALIB_RECORD_SIZE]);

/* Checks in[MBOT_CALIB_RECORD_SIZE] in the order blank, magic, version/length, CRC, fit
 * validity, and writes *calib only when the result is MBOT_CALIB_OK. */
mbot_calib_status_t mbot_calib_record_decode(const uint8_t in[MBOT_CALIB_RECORD_SIZE], mbot_calibration_t *calib);

#ifdef __cplusplus
}
#endif

#endif
