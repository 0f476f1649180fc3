/* Message assembly: the protocol messages (mbot_protocol/messages.h) built from the firmware's
 * state. Pure functions of their inputs; no I/O. */
#ifndef MBOT_APP_TELEMETRY_H
#define MBOT_APP_TELEMETRY_H

#include <stdbool.h>
#include <stdint.h>

#include "mbot_app/board.h"
#include "mbot_app/drive.h"
#include "mbot_core/calibration.h"
#include "mbot_protocol/messages.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Encoder ticks accumulated for the host with polarity applied ("positive drives forward"), and
 * the deltas since the previous encoders message. */
typedef struct mbot_tick_totals {
  int64_t left_ticks;
  int64_t right_ticks;
  int32_t left_raw_last; /* raw counters at the previous update */
  int32_t right_raw_last;
  int32_t left_delta; /* polarity-applied change in the last update */
  int32_t right_delta;
  uint64_t last_us;
  uint32_t delta_time_us;
  bool started;
} mbot_tick_totals_t;

void mbot_tick_totals_init(mbot_tick_totals_t *t);

/* Folds in the raw counters read at now_us (the first call only seeds). */
void mbot_tick_totals_update(mbot_tick_totals_t *t, const mbot_drive_config_t *config, int32_t left_raw,
                             int32_t right_raw, uint64_t now_us);

mbot_msg_odometry_t mbot_telemetry_odometry(const mbot_drive_t *drive, int64_t utime_us);
mbot_msg_encoders_t mbot_telemetry_encoders(const mbot_tick_totals_t *t, int64_t utime_us);

/* IMU message: gyro and accel as measured, no magnetometer (zeros), roll and pitch from the
 * accelerometer's gravity direction, yaw = yaw_rad (the integrated gyro z), temperature. */
mbot_msg_imu_t mbot_telemetry_imu(const mbot_board_imu_t *sample, float yaw_rad, int64_t utime_us);

/* The calibration as the protocol carries it, with the validity bit of each fit. */
void mbot_telemetry_fits(const mbot_calibration_t *calib, mbot_msg_wheel_fits_t *left, mbot_msg_wheel_fits_t *right,
                         uint8_t *valid_mask);

/* Inverse of the above for a received calib write. */
mbot_calibration_t mbot_telemetry_calibration_from(const mbot_msg_wheel_fits_t *left,
                                                   const mbot_msg_wheel_fits_t *right);

#ifdef __cplusplus
}
#endif

#endif
