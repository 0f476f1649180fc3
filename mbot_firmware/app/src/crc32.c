#include "mbot_app/crc32.h"

#define CRC32_POLY 0x04C11DB7u

/* Bitwise, one byte at a time: 8 shifts per byte. No table, so it costs no flash and no RAM;
 * it runs only at boot and when calibration is saved, over fewer than 64 bytes. */
uint32_t mbot_crc32_update(uint32_t crc, const uint8_t *data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    crc ^= (uint32_t)data[i] << 24;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80000000u) ? (crc << 1) ^ CRC32_POLY : crc << 1;
    }
  }
  return crc;
}

uint32_t mbot_crc32(const uint8_t *data, size_t n) { return mbot_crc32_update(MBOT_CRC32_INIT, data, n); }
