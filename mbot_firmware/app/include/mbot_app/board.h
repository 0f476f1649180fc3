/* The board seam: what the portable firmware (firmware.h) needs from the hardware. The RP2040
 * board layer implements these (mbot_firmware/rp2040/src/board_seam.c); host tests link a fake
 * (tests/unit/firmware/app/fake_board.cpp). A link-time seam: no function pointers, no virtual calls. */
#ifndef MBOT_APP_BOARD_H
#define MBOT_APP_BOARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mbot_board_imu {
  float gyro_radps[3]; /* robot frame: x forward, y left, z up (counter-clockwise positive) */
  float accel_mps2[3];
  float temp_c;
} mbot_board_imu_t;

/* Raw free-running quadrature counters (no polarity applied). */
void mbot_board_read_encoders(int32_t *left_ticks, int32_t *right_ticks);

/* One IMU sample; false if the IMU is absent or the read failed. */
bool mbot_board_read_imu(mbot_board_imu_t *sample);

/* Motor duties in [-1, 1], positive drives the robot forward (wiring polarity is the board's). */
void mbot_board_set_duty(float left, float right);

/* Non-volatile storage (the FRAM); false on a device error or an out-of-range address. */
bool mbot_board_storage_read(uint16_t addr, uint8_t *out, size_t n);
bool mbot_board_storage_write(uint16_t addr, const uint8_t *data, size_t n);

/* Queues one whole frame for the host link; false (nothing queued) if it does not fit. */
bool mbot_board_link_send(const uint8_t *bytes, size_t n);

#ifdef __cplusplus
}
#endif

#endif
