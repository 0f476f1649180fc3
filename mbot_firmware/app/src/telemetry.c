#include "mbot_app/telemetry.h"

#include <math.h>

#include "mbot_core/encoder.h"
#include "mbot_core/odometry.h"

void mbot_tick_totals_init(mbot_tick_totals_t *t) {
  t->left_ticks = 0;
  t->right_ticks = 0;
  t->left_raw_last = 0;
  t->right_raw_last = 0;
  t->left_delta = 0;
  t->right_delta = 0;
  t->last_us = 0u;
  t->delta_time_us = 0u;
  t->started = false;
}

void mbot_tick_totals_update(mbot_tick_totals_t *t, const mbot_drive_config_t *config, int32_t left_raw,
                             int32_t right_raw, uint64_t now_us) {
  if (!t->started) {
    t->started = true;
    t->left_raw_last = left_raw;
    t->right_raw_last = right_raw;
    t->last_us = now_us;
    return;
  }
  t->left_delta = config->left_encoder.polarity * mbot_encoder_tick_delta(t->left_raw_last, left_raw);
  t->right_delta = config->right_encoder.polarity * mbot_encoder_tick_delta(t->right_raw_last, right_raw);
  t->left_ticks += t->left_delta;
  t->right_ticks += t->right_delta;
  t->left_raw_last = left_raw;
  t->right_raw_last = right_raw;
  t->delta_time_us = (uint32_t)(now_us - t->last_us);
  t->last_us = now_us;
}

mbot_msg_odometry_t mbot_telemetry_odometry(const mbot_drive_t *drive, int64_t utime_us) {
  mbot_msg_odometry_t m;
  m.utime_us = utime_us;
  m.x_m = drive->pose.x_m;
  m.y_m = drive->pose.y_m;
  m.theta_rad = drive->pose.theta_rad;
  return m;
}

mbot_msg_encoders_t mbot_telemetry_encoders(const mbot_tick_totals_t *t, int64_t utime_us) {
  mbot_msg_encoders_t m;
  m.utime_us = utime_us;
  m.left_ticks = t->left_ticks;
  m.right_ticks = t->right_ticks;
  m.left_delta_ticks = t->left_delta;
  m.right_delta_ticks = t->right_delta;
  m.delta_time_us = t->delta_time_us;
  return m;
}

mbot_msg_imu_t mbot_telemetry_imu(const mbot_board_imu_t *s, float yaw_rad, int64_t utime_us) {
  mbot_msg_imu_t m;
  m.utime_us = utime_us;
  const float ax = s->accel_mps2[0];
  const float ay = s->accel_mps2[1];
  const float az = s->accel_mps2[2];
  for (int i = 0; i < 3; ++i) {
    m.gyro_radps[i] = s->gyro_radps[i];
    m.accel_mps2[i] = s->accel_mps2[i];
    m.mag_ut[i] = 0.0f;
  }
  /* Tilt from gravity: roll about x, pitch about y (aerospace sequence yaw-pitch-roll). */
  m.tb_angles_rad[0] = atan2f(ay, az);
  m.tb_angles_rad[1] = atan2f(-ax, sqrtf(ay * ay + az * az));
  m.tb_angles_rad[2] = mbot_wrap_angle(yaw_rad);
  m.temp_c = s->temp_c;
  return m;
}

static mbot_msg_wheel_fits_t fits_of(const mbot_wheel_calib_t *w) {
  mbot_msg_wheel_fits_t f;
  f.forward.slope = w->forward.slope;
  f.forward.intercept_mps = w->forward.intercept_mps;
  f.backward.slope = w->backward.slope;
  f.backward.intercept_mps = w->backward.intercept_mps;
  return f;
}

static mbot_wheel_calib_t wheel_of(const mbot_msg_wheel_fits_t *f) {
  mbot_wheel_calib_t w;
  w.forward.slope = f->forward.slope;
  w.forward.intercept_mps = f->forward.intercept_mps;
  w.backward.slope = f->backward.slope;
  w.backward.intercept_mps = f->backward.intercept_mps;
  return w;
}

void mbot_telemetry_fits(const mbot_calibration_t *calib, mbot_msg_wheel_fits_t *left, mbot_msg_wheel_fits_t *right,
                         uint8_t *valid_mask) {
  *left = fits_of(&calib->left);
  *right = fits_of(&calib->right);
  uint8_t mask = 0u;
  if (mbot_affine_fit_is_valid(&calib->left.forward, MBOT_DIR_FORWARD)) {
    mask |= MBOT_CALIB_VALID_LEFT_FORWARD;
  }
  if (mbot_affine_fit_is_valid(&calib->left.backward, MBOT_DIR_BACKWARD)) {
    mask |= MBOT_CALIB_VALID_LEFT_BACKWARD;
  }
  if (mbot_affine_fit_is_valid(&calib->right.forward, MBOT_DIR_FORWARD)) {
    mask |= MBOT_CALIB_VALID_RIGHT_FORWARD;
  }
  if (mbot_affine_fit_is_valid(&calib->right.backward, MBOT_DIR_BACKWARD)) {
    mask |= MBOT_CALIB_VALID_RIGHT_BACKWARD;
  }
  *valid_mask = mask;
}

mbot_calibration_t mbot_telemetry_calibration_from(const mbot_msg_wheel_fits_t *left,
                                                   const mbot_msg_wheel_fits_t *right) {
  mbot_calibration_t c;
  c.left = wheel_of(left);
  c.right = wheel_of(right);
  return c;
}
