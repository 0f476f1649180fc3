#include "mbot_app/calib_store.h"

#include <string.h>

#include "mbot_app/board.h"

mbot_calib_status_t mbot_calib_store_load(mbot_calibration_t *calib) {
  uint8_t record[MBOT_CALIB_RECORD_SIZE];
  if (!mbot_board_storage_read(MBOT_CALIB_RECORD_FRAM_ADDR, record, sizeof record)) {
    return MBOT_CALIB_NO_DEVICE;
  }
  return mbot_calib_record_decode(record, calib);
}

bool mbot_calib_store_save(const mbot_calibration_t *calib) {
  if (!mbot_calibration_is_valid(calib)) return false;
  uint8_t record[MBOT_CALIB_RECORD_SIZE];
  mbot_calib_record_encode(calib, record);
  if (!mbot_board_storage_write(MBOT_CALIB_RECORD_FRAM_ADDR, record, sizeof record)) return false;
  mbot_calibration_t readback;
  return mbot_calib_store_load(&readback) == MBOT_CALIB_OK && memcmp(&readback, calib, sizeof readback) == 0;
}
