/* I2C0 master (Synopsys DW_apb_i2c, datasheet 4.3) on GPIO4 (SDA) / GPIO5 (SCL), fast mode
 * (400 kHz), 7-bit addresses, polled with a timeout. Used at start-up (probe, calibration load)
 * and once per control loop (one IMU read, ~0.35 ms on the wire). */
#ifndef MBOT_RP2040_I2C_H
#define MBOT_RP2040_I2C_H

#include <stddef.h>
#include <stdint.h>

typedef enum i2c_result {
  I2C_OK = 0,
  I2C_NACK = 1,   /* address or data not acknowledged (TX_ABRT) */
  I2C_TIMEOUT = 2 /* bus stuck or device stretching beyond the transfer's time budget */
} i2c_result_t;

void i2c_init(void);

/* One transaction: START, addr+W, wdata[0..wn), then, if rn > 0, RESTART, addr+R, rn bytes into
 * rdata; STOP at the end. wn + rn >= 1. */
i2c_result_t i2c_transfer(uint8_t addr, const uint8_t *wdata, size_t wn, uint8_t *rdata, size_t rn);

#endif
