/* Bosch BHI160B driver: start-up (patch upload with the chip's CRC check, CPU start, virtual
 * sensor configuration) and FIFO reading, over a small bus interface the board implements with
 * its I2C master and the chip's interrupt pin (GPIO22 on the MBot board). Portable C: the host
 * tests run it against a fake chip.
 *
 * Start-up (mbot_bhi160b_start), each step's failure named by mbot_bhi160b_result_t:
 *   1. product id (0x90) must be 0x83                                    NOT_FOUND
 *   2. the patch image's header (bhi160b_protocol.h)                      NO_PATCH, PATCH_INVALID
 *   3. ROM version (0x70) must be the one the patch is built for          ROM_MISMATCH
 *   4. reset request (0x9B = 1), chip control = host upload (0x34 = 2), upload address 0
 *      (0x94/0x95), the payload to 0x96 in writes of 32 bytes, words reversed
 *   5. the chip's upload CRC (0x97..0x9A) must equal the header's         CRC_MISMATCH
 *      (on a mismatch chip control goes back to 0: the CPU is never started on a bad image)
 *   6. chip control = CPU run (0x34 = 1); within start_timeout_us the FIFO must deliver the
 *      meta event "initialized"                                          NOT_STARTED
 *   7. accelerometer (id 1) and gyroscope (id 4) configured on parameter page 3 (parameter
 *      0x40 + id: u16 rate Hz, u16 max latency ms = 0, u16 sensitivity = 0, u16 dynamic range),
 *      each acknowledged on 0x3A with the request value                  CONFIG_FAILED
 *   Any bus error                                                         BUS_ERROR
 *
 * Running (mbot_bhi160b_poll, once per control loop): when the interrupt pin is asserted or a
 * transfer is unfinished, reads "bytes remaining" (0x38/0x39) to start a transfer, then reads
 * it through the 50-byte window (byte k of a transfer at register k mod 50), at most
 * max_bytes_per_poll bytes per call so the loop's time stays bounded; events cut at a read's
 * end are kept for the next read. The sample (mbot_bhi160b_sample) is the mean of the gyro and
 * accelerometer events parsed since the previous sample, or the previous sample again when none
 * arrived; after stale_polls polls without a gyro event the sample is refused (the IMU stopped).
 * Units: gyro rad/s, accel m/s^2, axes as the chip reports them (x, y, z; the chip's frame is
 * the board's, as in the stock firmware's identity mapping matrix); temperature 0 (the
 * BHI160B's accelerometer and gyroscope events carry none). */
#ifndef MBOT_APP_BHI160B_H
#define MBOT_APP_BHI160B_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mbot_app/bhi160b_protocol.h"
#include "mbot_app/board.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Register access to one chip (the board binds the I2C address in ctx). Every function returns
 * false on a bus error (NACK, timeout). */
typedef struct mbot_bhi160b_bus {
  void *ctx;
  bool (*write)(void *ctx, uint8_t reg, const uint8_t *data, size_t n);
  bool (*read)(void *ctx, uint8_t reg, uint8_t *out, size_t n);
  bool (*int_asserted)(void *ctx); /* the chip's interrupt pin (active high) */
  void (*delay_us)(void *ctx, uint32_t us);
} mbot_bhi160b_bus_t;

typedef enum mbot_bhi160b_result {
  MBOT_BHI160B_OK = 0,
  MBOT_BHI160B_NOT_FOUND = 1,
  MBOT_BHI160B_NO_PATCH = 2,
  MBOT_BHI160B_PATCH_INVALID = 3,
  MBOT_BHI160B_ROM_MISMATCH = 4,
  MBOT_BHI160B_CRC_MISMATCH = 5,
  MBOT_BHI160B_NOT_STARTED = 6,
  MBOT_BHI160B_CONFIG_FAILED = 7,
  MBOT_BHI160B_BUS_ERROR = 8
} mbot_bhi160b_result_t;

/* Short English text, e.g. "upload CRC mismatch"; never NULL. */
const char *mbot_bhi160b_result_str(mbot_bhi160b_result_t result);

typedef struct mbot_bhi160b_config {
  uint16_t rate_hz;            /* accelerometer and gyroscope output rate (default 100) */
  uint16_t accel_range_g;      /* default 4 */
  uint16_t gyro_range_dps;     /* default 500 (the ICM-20948 path's range) */
  uint32_t start_timeout_us;   /* wait for "initialized" after the CPU start (default 500 ms) */
  uint32_t ack_timeout_us;     /* wait for each parameter acknowledge (default 50 ms) */
  uint16_t max_bytes_per_poll; /* FIFO bytes read per poll at most (default 200) */
  uint16_t stale_polls;        /* polls without a gyro event before samples are refused (5) */
} mbot_bhi160b_config_t;

mbot_bhi160b_config_t mbot_bhi160b_default_config(void);

typedef struct mbot_bhi160b_stats {
  mbot_bhi160b_events_t events; /* everything parsed since the start */
  uint32_t unknown_id_stops;    /* transfers cut short by an id of unknown size */
  uint32_t bus_errors;          /* failed polls */
} mbot_bhi160b_stats_t;

typedef struct mbot_bhi160b {
  mbot_bhi160b_bus_t bus;
  mbot_bhi160b_config_t config;
  mbot_bhi160b_result_t result; /* of the last start */
  uint32_t crc_expected;        /* header CRC, and what the chip computed */
  uint32_t crc_chip;
  uint16_t transfer_left;   /* bytes of the current FIFO transfer not yet read */
  uint16_t transfer_offset; /* bytes of it already read */
  uint8_t carry[MBOT_BHI160B_MAX_EVENT_BYTES];
  uint8_t carry_bytes;           /* an event cut at the previous read's end */
  mbot_bhi160b_events_t pending; /* parsed since the last sample */
  bool have_sample;
  mbot_board_imu_t sample;
  uint16_t polls_without_gyro;
  mbot_bhi160b_stats_t stats;
} mbot_bhi160b_t;

/* True if the chip on bus answers product id 0x83. */
bool mbot_bhi160b_detect(const mbot_bhi160b_bus_t *bus);

/* Start-up as described above with the patch image[0..len) (len 0: no patch in this build).
 * config NULL means the defaults. The result is also kept in dev->result. */
mbot_bhi160b_result_t mbot_bhi160b_start(mbot_bhi160b_t *dev, const mbot_bhi160b_bus_t *bus, const uint8_t *image,
                                         size_t len, const mbot_bhi160b_config_t *config);

/* Reads what the FIFO holds (see above); false on a bus error. Only after a successful start. */
bool mbot_bhi160b_poll(mbot_bhi160b_t *dev);

/* The sample for this loop (see above); false if there is none or it is stale. */
bool mbot_bhi160b_sample(mbot_bhi160b_t *dev, mbot_board_imu_t *out);

#ifdef __cplusplus
}
#endif

#endif
