// The FRAM calibration record: round trip, and every kind of damage reported as its own status.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mbot_app/bytes.h"
#include "mbot_app/calib_record.h"
#include "mbot_app/crc32.h"

namespace {

mbot_calibration_t sample_calibration() {
  mbot_calibration_t c = mbot_calibration_default();
  c.left.forward.slope = 1.05f;
  c.right.backward.intercept_mps = 0.051f;
  return c;
}

TEST(CalibRecord, RoundTripsBitExactly) {
  const mbot_calibration_t c = sample_calibration();
  uint8_t record[MBOT_CALIB_RECORD_SIZE];
  mbot_calib_record_encode(&c, record);
  EXPECT_EQ(mbot_get_u32le(record), MBOT_CALIB_RECORD_MAGIC);
  EXPECT_EQ(std::memcmp(record, "MBCL", 4), 0);
  mbot_calibration_t back;
  ASSERT_EQ(mbot_calib_record_decode(record, &back), MBOT_CALIB_OK);
  EXPECT_EQ(std::memcmp(&back, &c, sizeof c), 0);
}

TEST(CalibRecord, BlankMemoryIsBlankNotDamaged) {
  uint8_t record[MBOT_CALIB_RECORD_SIZE];
  mbot_calibration_t out = sample_calibration();
  const mbot_calibration_t before = out;
  std::memset(record, 0xFF, sizeof record);
  EXPECT_EQ(mbot_calib_record_decode(record, &out), MBOT_CALIB_BLANK);
  std::memset(record, 0x00, sizeof record);
  EXPECT_EQ(mbot_calib_record_decode(record, &out), MBOT_CALIB_BLANK);
  EXPECT_EQ(std::memcmp(&out, &before, sizeof out), 0);
}

TEST(CalibRecord, EverySingleByteCorruptionIsRefused) {
  const mbot_calibration_t c = sample_calibration();
  uint8_t good[MBOT_CALIB_RECORD_SIZE];
  mbot_calib_record_encode(&c, good);
  for (size_t i = 0; i < MBOT_CALIB_RECORD_SIZE; ++i) {
    uint8_t bad[MBOT_CALIB_RECORD_SIZE];
    std::memcpy(bad, good, sizeof bad);
    bad[i] ^= 0x10u;
    mbot_calibration_t out;
    const mbot_calib_status_t st = mbot_calib_record_decode(bad, &out);
    EXPECT_NE(st, MBOT_CALIB_OK) << "byte " << i;
    if (i < 4)
      EXPECT_EQ(st, MBOT_CALIB_BAD_MAGIC) << i;
    else if (i < 8)
      EXPECT_EQ(st, MBOT_CALIB_BAD_VERSION) << i;
    else
      EXPECT_EQ(st, MBOT_CALIB_BAD_CRC) << i;
  }
}

TEST(CalibRecord, IntactButImplausibleFitsAreRefused) {
  mbot_calibration_t c = sample_calibration();
  c.right.forward.slope = 50.0f;  // beyond MBOT_CALIB_SLOPE_MAX
  uint8_t record[MBOT_CALIB_RECORD_SIZE];
  mbot_calib_record_encode(&c, record);
  mbot_calibration_t out;
  EXPECT_EQ(mbot_calib_record_decode(record, &out), MBOT_CALIB_INVALID_FIT);
  c.right.forward.slope = NAN;
  mbot_calib_record_encode(&c, record);
  EXPECT_EQ(mbot_calib_record_decode(record, &out), MBOT_CALIB_INVALID_FIT);
}

TEST(CalibRecord, EveryStatusHasAName) {
  for (int s = MBOT_CALIB_OK; s <= MBOT_CALIB_NO_DEVICE; ++s) {
    EXPECT_STRNE(mbot_calib_status_str(static_cast<mbot_calib_status_t>(s)), "unknown");
  }
}

}  // namespace
