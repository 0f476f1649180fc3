/* Bosch BHI160B sensor hub: the host interface as plain data, no bus access (the driver is
 * bhi160b.h). Learnt from Bosch's BHy1 host driver (BSD-3-Clause, as shipped in the stock MBot
 * firmware, mbot/include/mbot/imu/bhy.h) and the BHI160B datasheet; written anew.
 *
 * RAM patch image (the file Bosch ships, e.g. the stock firmware's BHI160B_fw.h as a C array):
 *   0..1   magic 0x2A 0x65
 *   2..3   signature flags, little-endian; bits 12:11 name the ROM the patch is built for
 *          (0 any, 1 "DI01" ROM 0x2112, 2 "DI02" unsupported, 3 "DI03" ROM 0x2DAD = BHI160B)
 *   4..7   CRC of the payload as the chip computes it while receiving it, little-endian (the
 *          host never computes it: it compares this field with the chip's upload CRC register)
 *   8..15  not interpreted here
 *   16..   payload, uploaded in 4-byte words, each word's bytes sent in reverse order
 * The payload length is the image length minus 16 and must be a positive multiple of 4.
 *
 * FIFO events (little-endian, first byte the sensor id): padding 0 (1 byte); 3-axis vectors
 * (accelerometer 1, magnetometer 2, orientation 3, gyroscope 4, gravity 9, linear acceleration
 * 10; +32 for the wake-up FIFO's copies) 8 bytes: id, int16 x, y, z, uint8 status; quaternions
 * (rotation vector 11, game rotation vector 15, geomagnetic rotation vector 20, +32) 11 bytes;
 * uncalibrated vectors (14, 16, +32) 14 bytes; timestamps LSW/MSW (252/253, wake-up 246/247)
 * 3 bytes; meta events (254, wake-up 248) 4 bytes: id, event type, sensor, value; debug (245)
 * 14 bytes. Any other id has an unknown size: parsing stops there. Vector scale: full scale
 * (int16 +-32768) = the configured dynamic range (g for the accelerometer, deg/s for the
 * gyroscope). */
#ifndef MBOT_APP_BHI160B_PROTOCOL_H
#define MBOT_APP_BHI160B_PROTOCOL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- registers (7-bit I2C address 0x28, or 0x29 with SA0 high) ---- */
#define MBOT_BHI160B_ADDR_LOW 0x28u
#define MBOT_BHI160B_ADDR_HIGH 0x29u
#define MBOT_BHI160B_REG_BUFFER 0x00u /* FIFO window 0x00..0x31 (50 bytes) */
#define MBOT_BHI160B_BUFFER_BYTES 50u
#define MBOT_BHI160B_REG_CHIP_CONTROL 0x34u /* bit 0 CPU run request, bit 1 host upload */
#define MBOT_BHI160B_REG_HOST_STATUS 0x35u
#define MBOT_BHI160B_REG_INT_STATUS 0x36u
#define MBOT_BHI160B_REG_CHIP_STATUS 0x37u
#define MBOT_BHI160B_REG_BYTES_REMAINING 0x38u /* 0x38 LSB, 0x39 MSB */
#define MBOT_BHI160B_REG_PARAM_ACK 0x3Au
#define MBOT_BHI160B_REG_PARAM_PAGE 0x54u
#define MBOT_BHI160B_REG_PARAM_WRITE 0x5Cu   /* 8-byte parameter write buffer 0x5C..0x63 */
#define MBOT_BHI160B_REG_PARAM_REQUEST 0x64u /* bit 7 = write */
#define MBOT_BHI160B_REG_ROM_VERSION 0x70u   /* 2 bytes, little-endian */
#define MBOT_BHI160B_REG_PRODUCT_ID 0x90u
#define MBOT_BHI160B_REG_REVISION_ID 0x91u
#define MBOT_BHI160B_REG_UPLOAD_ADDR 0x94u /* 0x94 LSB, 0x95 MSB */
#define MBOT_BHI160B_REG_UPLOAD_DATA 0x96u
#define MBOT_BHI160B_REG_UPLOAD_CRC 0x97u /* 4 bytes, little-endian */
#define MBOT_BHI160B_REG_RESET_REQUEST 0x9Bu

#define MBOT_BHI160B_PRODUCT_ID 0x83u
#define MBOT_BHI160B_CHIP_CTRL_CPU_RUN 0x01u
#define MBOT_BHI160B_CHIP_CTRL_HOST_UPLOAD 0x02u
#define MBOT_BHI160B_ROM_DI01 0x2112u
#define MBOT_BHI160B_ROM_DI03 0x2DADu
#define MBOT_BHI160B_PARAM_PAGE_SENSORS 3u
#define MBOT_BHI160B_PARAM_SENSOR_CONFIG(id) ((uint8_t)(0x40u + (id))) /* page 3 */
#define MBOT_BHI160B_PARAM_WRITE_FLAG 0x80u

/* ---- sensor ids and meta events ---- */
#define MBOT_BHI160B_ID_PADDING 0u
#define MBOT_BHI160B_ID_ACCEL 1u
#define MBOT_BHI160B_ID_MAG 2u
#define MBOT_BHI160B_ID_ORIENTATION 3u
#define MBOT_BHI160B_ID_GYRO 4u
#define MBOT_BHI160B_ID_WAKEUP_OFFSET 32u
#define MBOT_BHI160B_ID_DEBUG 245u
#define MBOT_BHI160B_ID_TIMESTAMP_LSW_WAKEUP 246u
#define MBOT_BHI160B_ID_TIMESTAMP_MSW_WAKEUP 247u
#define MBOT_BHI160B_ID_META_WAKEUP 248u
#define MBOT_BHI160B_ID_TIMESTAMP_LSW 252u
#define MBOT_BHI160B_ID_TIMESTAMP_MSW 253u
#define MBOT_BHI160B_ID_META 254u
#define MBOT_BHI160B_META_FIFO_OVERFLOW 12u
#define MBOT_BHI160B_META_INITIALIZED 16u
#define MBOT_BHI160B_MAX_EVENT_BYTES 14u

/* ---- the RAM patch image ---- */
#define MBOT_BHI160B_PATCH_HEADER_BYTES 16u
#define MBOT_BHI160B_PATCH_MAGIC0 0x2Au
#define MBOT_BHI160B_PATCH_MAGIC1 0x65u

typedef enum mbot_bhi160b_patch_status {
  MBOT_BHI160B_PATCH_OK = 0,
  MBOT_BHI160B_PATCH_EMPTY = 1,          /* no image (the build had no patch) */
  MBOT_BHI160B_PATCH_TOO_SHORT = 2,      /* shorter than the header plus one word */
  MBOT_BHI160B_PATCH_BAD_MAGIC = 3,      /* bytes 0..1 are not 2A 65 */
  MBOT_BHI160B_PATCH_BAD_LENGTH = 4,     /* payload not a multiple of 4 bytes */
  MBOT_BHI160B_PATCH_UNSUPPORTED_ROM = 5 /* built for the DI02 ROM, which Bosch does not support */
} mbot_bhi160b_patch_status_t;

typedef struct mbot_bhi160b_patch {
  const uint8_t *payload; /* points into the image */
  size_t payload_bytes;
  uint32_t crc;          /* header bytes 4..7 */
  uint16_t flags;        /* header bytes 2..3 */
  uint16_t expected_rom; /* 0 (any), MBOT_BHI160B_ROM_DI01 or MBOT_BHI160B_ROM_DI03 */
} mbot_bhi160b_patch_t;

/* Checks the header of image[0..len) (in the order of the enum) and fills *out on success.
 * image may be NULL only when len == 0 (-> EMPTY). */
mbot_bhi160b_patch_status_t mbot_bhi160b_patch_parse(const uint8_t *image, size_t len, mbot_bhi160b_patch_t *out);

/* Short English text for a status, e.g. "bad magic"; never NULL. */
const char *mbot_bhi160b_patch_status_str(mbot_bhi160b_patch_status_t status);

/* Copies the payload bytes from offset (a multiple of 4) as they go on the bus, each 4-byte word
 * reversed, at most cap bytes (rounded down to whole words). Returns the bytes written. */
size_t mbot_bhi160b_patch_bus_bytes(const mbot_bhi160b_patch_t *patch, size_t offset, uint8_t *out, size_t cap);

/* ---- FIFO events ---- */

/* Bytes of an event starting with id (id included); 0 if the size of id is not known. */
size_t mbot_bhi160b_event_bytes(uint8_t id);

/* What a run of FIFO bytes contained. Sums are kept so the caller can average several samples
 * of one sensor delivered between two reads. */
typedef struct mbot_bhi160b_events {
  int32_t gyro_sum[3]; /* raw int16 sums of the gyroscope events (either FIFO) */
  uint32_t gyro_count;
  int32_t accel_sum[3];
  uint32_t accel_count;
  uint32_t other_events; /* known events of sensors not used here */
  uint32_t timestamp_events;
  uint32_t meta_events;
  uint32_t fifo_overflows; /* meta event FIFO overflow */
  uint32_t initialized;    /* meta event "initialized" (after the CPU starts the patch) */
  uint32_t padding_bytes;
} mbot_bhi160b_events_t;

typedef enum mbot_bhi160b_parse_end {
  MBOT_BHI160B_PARSE_ALL = 0,        /* every byte consumed */
  MBOT_BHI160B_PARSE_INCOMPLETE = 1, /* the last event is cut short: keep the rest for later */
  MBOT_BHI160B_PARSE_UNKNOWN_ID = 2  /* an id of unknown size: the rest cannot be parsed */
} mbot_bhi160b_parse_end_t;

/* Parses whole events from bytes[0..n) into *events (added to what it holds); *consumed says
 * how many bytes were used. */
mbot_bhi160b_parse_end_t mbot_bhi160b_parse(const uint8_t *bytes, size_t n, mbot_bhi160b_events_t *events,
                                            size_t *consumed);

/* SI value of a raw vector component for a dynamic range (g or deg/s). */
float mbot_bhi160b_accel_mps2(float raw, uint16_t range_g);
float mbot_bhi160b_gyro_radps(float raw, uint16_t range_dps);

#ifdef __cplusplus
}
#endif

#endif
