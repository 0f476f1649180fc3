/* The board's IMU, whichever it is: probed once at boot, then read once per control loop.
 *
 * Probe order: a BHI160B at 0x28 then 0x29 (product id 0x83), then an ICM-20948 (imu.h). A
 * BHI160B is started with the RAM patch linked into this build (mbot-bhi160b-patch, CMake option
 * MBOT_BHI160B_PATCH; an empty blob without it) by the portable driver (mbot_app/bhi160b.h) over
 * I2C0, its interrupt pin on GPIO22 (input, pull-down). */
#ifndef MBOT_RP2040_IMUS_H
#define MBOT_RP2040_IMUS_H

#include <stdbool.h>
#include <stdint.h>

#include "mbot_app/board.h"

/* Probes and starts the IMU. *kind: MBOT_IMU_KIND_* (mbot_protocol/messages.h); *load:
 * MBOT_IMU_LOAD_OK or, for a BHI160B, the mbot_bhi160b_result_t of its start. True if an IMU is
 * in use. */
bool imus_init(uint8_t *kind, uint8_t *load);

/* One sample of the IMU in use; false if there is none or the read failed. */
bool imus_read(mbot_board_imu_t *sample);

#endif
