#include "mbot_protocol/messages.h"

#include <math.h>

#include "wire.h"

const char *mbot_proto_status_str(mbot_proto_status_t status) {
  switch (status) {
    case MBOT_PROTO_OK: return "ok";
    case MBOT_PROTO_ERR_NULL: return "null pointer";
    case MBOT_PROTO_ERR_LENGTH: return "wrong payload length";
    case MBOT_PROTO_ERR_NONFINITE: return "non-finite float";
    case MBOT_PROTO_ERR_RANGE: return "field out of range";
  }
  return "unknown status";
}

const char *mbot_imu_kind_str(uint8_t imu_kind) {
  switch (imu_kind) {
    case MBOT_IMU_KIND_NONE: return "none";
    case MBOT_IMU_KIND_ICM20948: return "ICM-20948";
    case MBOT_IMU_KIND_BHI160B: return "BHI160B";
    default: return "unknown";
  }
}

const char *mbot_imu_load_str(uint8_t imu_load) {
  static const char *const names[MBOT_IMU_LOAD_MAX + 1u] = {"in use",
                                                            "not found",
                                                            "no patch in this build",
                                                            "patch invalid",
                                                            "patch built for another ROM",
                                                            "upload CRC mismatch",
                                                            "patch did not start",
                                                            "sensor configuration not acknowledged",
                                                            "I2C error"};
  return imu_load <= MBOT_IMU_LOAD_MAX ? names[imu_load] : "unknown";
}

/* ---- shared checks: one rule set for encode (refuse to send) and decode (refuse to accept) ---- */

static mbot_proto_status_t finite_status(const float *v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(v[i])) return MBOT_PROTO_ERR_NONFINITE;
  }
  return MBOT_PROTO_OK;
}

static mbot_proto_status_t first_error(mbot_proto_status_t a, mbot_proto_status_t b) {
  return a != MBOT_PROTO_OK ? a : b;
}

static bool duty_in_range(float duty) { return duty >= -1.0f && duty <= 1.0f; }

static bool calib_source_valid(uint8_t s) { return s == MBOT_CALIB_SOURCE_DEFAULTS || s == MBOT_CALIB_SOURCE_STORED; }

static bool calib_write_result_valid(uint8_t r) {
  return r == MBOT_CALIB_WRITE_NONE || r == MBOT_CALIB_WRITE_ACCEPTED || r == MBOT_CALIB_WRITE_REJECTED ||
         r == MBOT_CALIB_WRITE_STORAGE_FAILED;
}

static mbot_proto_status_t wheel_fits_status(const mbot_msg_wheel_fits_t *w) {
  const float v[4] = {w->forward.slope, w->forward.intercept_mps, w->backward.slope, w->backward.intercept_mps};
  return finite_status(v, 4);
}

/* Length of the banner text before its NUL, or MBOT_BANNER_TEXT_BYTES if there is none or a
 * character before it is not printable ASCII. */
static size_t banner_text_len(const char *text) {
  for (size_t i = 0; i < MBOT_BANNER_TEXT_BYTES; ++i) {
    const unsigned char ch = (unsigned char)text[i];
    if (ch == 0u) return i;
    if (ch < 0x20u || ch > 0x7Eu) break;
  }
  return MBOT_BANNER_TEXT_BYTES;
}

/* Common refusals of every decoder, before any byte is read. */
static mbot_proto_status_t decode_args(const uint8_t *buf, size_t len, const void *msg, size_t size) {
  if (buf == NULL || msg == NULL) return MBOT_PROTO_ERR_NULL;
  return len == size ? MBOT_PROTO_OK : MBOT_PROTO_ERR_LENGTH;
}

static bool encode_args(const void *msg, const uint8_t *buf, size_t cap, size_t size) {
  return msg != NULL && buf != NULL && cap >= size;
}

/* Reads a bool byte; any value but 0 and 1 clears *ok. */
static bool get_bool(const uint8_t **p, bool *ok) {
  const uint8_t v = get_u8(p);
  if (v > 1u) *ok = false;
  return v == 1u;
}

static uint8_t *put_wheel_fits(uint8_t *p, const mbot_msg_wheel_fits_t *w) {
  p = put_f32(p, w->forward.slope);
  p = put_f32(p, w->forward.intercept_mps);
  p = put_f32(p, w->backward.slope);
  return put_f32(p, w->backward.intercept_mps);
}

static mbot_msg_wheel_fits_t get_wheel_fits(const uint8_t **p) {
  mbot_msg_wheel_fits_t w;
  w.forward.slope = get_f32(p);
  w.forward.intercept_mps = get_f32(p);
  w.backward.slope = get_f32(p);
  w.backward.intercept_mps = get_f32(p);
  return w;
}

/* ---- timesync ---- */

size_t mbot_msg_timesync_encode(const mbot_msg_timesync_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_TIMESYNC_BYTES)) return 0;
  put_i64(buf, msg->utime_us);
  return MBOT_MSG_TIMESYNC_BYTES;
}

mbot_proto_status_t mbot_msg_timesync_decode(const uint8_t *buf, size_t len, mbot_msg_timesync_t *msg) {
  const mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_TIMESYNC_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  msg->utime_us = get_i64(&p);
  return MBOT_PROTO_OK;
}

/* ---- odometry ---- */

static mbot_proto_status_t odometry_status(const mbot_msg_odometry_t *m) {
  const float v[3] = {m->x_m, m->y_m, m->theta_rad};
  return finite_status(v, 3);
}

size_t mbot_msg_odometry_encode(const mbot_msg_odometry_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_ODOMETRY_BYTES)) return 0;
  if (odometry_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_f32(p, msg->x_m);
  p = put_f32(p, msg->y_m);
  put_f32(p, msg->theta_rad);
  return MBOT_MSG_ODOMETRY_BYTES;
}

mbot_proto_status_t mbot_msg_odometry_decode(const uint8_t *buf, size_t len, mbot_msg_odometry_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_ODOMETRY_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_odometry_t m;
  m.utime_us = get_i64(&p);
  m.x_m = get_f32(&p);
  m.y_m = get_f32(&p);
  m.theta_rad = get_f32(&p);
  st = odometry_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- reset odometry ---- */

static mbot_proto_status_t reset_odometry_status(const mbot_msg_reset_odometry_t *m) {
  const float v[3] = {m->x_m, m->y_m, m->theta_rad};
  return finite_status(v, 3);
}

size_t mbot_msg_reset_odometry_encode(const mbot_msg_reset_odometry_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_RESET_ODOMETRY_BYTES)) return 0;
  if (reset_odometry_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_f32(buf, msg->x_m);
  p = put_f32(p, msg->y_m);
  put_f32(p, msg->theta_rad);
  return MBOT_MSG_RESET_ODOMETRY_BYTES;
}

mbot_proto_status_t mbot_msg_reset_odometry_decode(const uint8_t *buf, size_t len, mbot_msg_reset_odometry_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_RESET_ODOMETRY_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_reset_odometry_t m;
  m.x_m = get_f32(&p);
  m.y_m = get_f32(&p);
  m.theta_rad = get_f32(&p);
  st = reset_odometry_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- velocity command ---- */

static mbot_proto_status_t velocity_cmd_status(const mbot_msg_velocity_cmd_t *m) {
  const float v[2] = {m->trans_v_mps, m->angular_v_radps};
  return finite_status(v, 2);
}

size_t mbot_msg_velocity_cmd_encode(const mbot_msg_velocity_cmd_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_VELOCITY_CMD_BYTES)) return 0;
  if (velocity_cmd_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_f32(p, msg->trans_v_mps);
  put_f32(p, msg->angular_v_radps);
  return MBOT_MSG_VELOCITY_CMD_BYTES;
}

mbot_proto_status_t mbot_msg_velocity_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_velocity_cmd_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_VELOCITY_CMD_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_velocity_cmd_t m;
  m.utime_us = get_i64(&p);
  m.trans_v_mps = get_f32(&p);
  m.angular_v_radps = get_f32(&p);
  st = velocity_cmd_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- IMU ---- */

static mbot_proto_status_t imu_status(const mbot_msg_imu_t *m) {
  mbot_proto_status_t st = finite_status(m->gyro_radps, 3);
  st = first_error(st, finite_status(m->accel_mps2, 3));
  st = first_error(st, finite_status(m->mag_ut, 3));
  st = first_error(st, finite_status(m->tb_angles_rad, 3));
  return first_error(st, finite_status(&m->temp_c, 1));
}

static uint8_t *put_vec3(uint8_t *p, const float v[3]) {
  for (int i = 0; i < 3; ++i) p = put_f32(p, v[i]);
  return p;
}

static void get_vec3(const uint8_t **p, float v[3]) {
  for (int i = 0; i < 3; ++i) v[i] = get_f32(p);
}

size_t mbot_msg_imu_encode(const mbot_msg_imu_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_IMU_BYTES)) return 0;
  if (imu_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_vec3(p, msg->gyro_radps);
  p = put_vec3(p, msg->accel_mps2);
  p = put_vec3(p, msg->mag_ut);
  p = put_vec3(p, msg->tb_angles_rad);
  put_f32(p, msg->temp_c);
  return MBOT_MSG_IMU_BYTES;
}

mbot_proto_status_t mbot_msg_imu_decode(const uint8_t *buf, size_t len, mbot_msg_imu_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_IMU_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_imu_t m;
  m.utime_us = get_i64(&p);
  get_vec3(&p, m.gyro_radps);
  get_vec3(&p, m.accel_mps2);
  get_vec3(&p, m.mag_ut);
  get_vec3(&p, m.tb_angles_rad);
  m.temp_c = get_f32(&p);
  st = imu_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- encoders ---- */

size_t mbot_msg_encoders_encode(const mbot_msg_encoders_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_ENCODERS_BYTES)) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_i64(p, msg->left_ticks);
  p = put_i64(p, msg->right_ticks);
  p = put_i32(p, msg->left_delta_ticks);
  p = put_i32(p, msg->right_delta_ticks);
  put_u32(p, msg->delta_time_us);
  return MBOT_MSG_ENCODERS_BYTES;
}

mbot_proto_status_t mbot_msg_encoders_decode(const uint8_t *buf, size_t len, mbot_msg_encoders_t *msg) {
  const mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_ENCODERS_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  msg->utime_us = get_i64(&p);
  msg->left_ticks = get_i64(&p);
  msg->right_ticks = get_i64(&p);
  msg->left_delta_ticks = get_i32(&p);
  msg->right_delta_ticks = get_i32(&p);
  msg->delta_time_us = get_u32(&p);
  return MBOT_PROTO_OK;
}

/* ---- wheel duty command ---- */

static mbot_proto_status_t wheel_duty_cmd_status(const mbot_msg_wheel_duty_cmd_t *m) {
  const float v[2] = {m->left_duty, m->right_duty};
  const mbot_proto_status_t st = finite_status(v, 2);
  if (st != MBOT_PROTO_OK) return st;
  return duty_in_range(m->left_duty) && duty_in_range(m->right_duty) ? MBOT_PROTO_OK : MBOT_PROTO_ERR_RANGE;
}

size_t mbot_msg_wheel_duty_cmd_encode(const mbot_msg_wheel_duty_cmd_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_WHEEL_DUTY_CMD_BYTES)) return 0;
  if (wheel_duty_cmd_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_f32(p, msg->left_duty);
  put_f32(p, msg->right_duty);
  return MBOT_MSG_WHEEL_DUTY_CMD_BYTES;
}

mbot_proto_status_t mbot_msg_wheel_duty_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_wheel_duty_cmd_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_WHEEL_DUTY_CMD_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_wheel_duty_cmd_t m;
  m.utime_us = get_i64(&p);
  m.left_duty = get_f32(&p);
  m.right_duty = get_f32(&p);
  st = wheel_duty_cmd_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- wheel speed command ---- */

static mbot_proto_status_t wheel_speed_cmd_status(const mbot_msg_wheel_speed_cmd_t *m) {
  const float v[2] = {m->left_mps, m->right_mps};
  return finite_status(v, 2);
}

size_t mbot_msg_wheel_speed_cmd_encode(const mbot_msg_wheel_speed_cmd_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_WHEEL_SPEED_CMD_BYTES)) return 0;
  if (wheel_speed_cmd_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_f32(p, msg->left_mps);
  put_f32(p, msg->right_mps);
  return MBOT_MSG_WHEEL_SPEED_CMD_BYTES;
}

mbot_proto_status_t mbot_msg_wheel_speed_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_wheel_speed_cmd_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_WHEEL_SPEED_CMD_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_wheel_speed_cmd_t m;
  m.utime_us = get_i64(&p);
  m.left_mps = get_f32(&p);
  m.right_mps = get_f32(&p);
  st = wheel_speed_cmd_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- calibration request ---- */

size_t mbot_msg_calib_request_encode(const mbot_msg_calib_request_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_CALIB_REQUEST_BYTES)) return 0;
  put_u16(buf, msg->request_id);
  return MBOT_MSG_CALIB_REQUEST_BYTES;
}

mbot_proto_status_t mbot_msg_calib_request_decode(const uint8_t *buf, size_t len, mbot_msg_calib_request_t *msg) {
  const mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_CALIB_REQUEST_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  msg->request_id = get_u16(&p);
  return MBOT_PROTO_OK;
}

/* ---- calibration data ---- */

static mbot_proto_status_t calib_data_status(const mbot_msg_calib_data_t *m) {
  const mbot_proto_status_t st = first_error(wheel_fits_status(&m->left), wheel_fits_status(&m->right));
  if (st != MBOT_PROTO_OK) return st;
  const bool ok = calib_source_valid(m->source) && calib_write_result_valid(m->write_result) &&
                  (m->valid_mask & ~MBOT_CALIB_VALID_ALL) == 0u;
  return ok ? MBOT_PROTO_OK : MBOT_PROTO_ERR_RANGE;
}

size_t mbot_msg_calib_data_encode(const mbot_msg_calib_data_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_CALIB_DATA_BYTES)) return 0;
  if (calib_data_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_u16(buf, msg->request_id);
  p = put_u8(p, msg->source);
  p = put_u8(p, msg->write_result);
  p = put_wheel_fits(p, &msg->left);
  p = put_wheel_fits(p, &msg->right);
  put_u8(p, msg->valid_mask);
  return MBOT_MSG_CALIB_DATA_BYTES;
}

mbot_proto_status_t mbot_msg_calib_data_decode(const uint8_t *buf, size_t len, mbot_msg_calib_data_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_CALIB_DATA_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_calib_data_t m;
  m.request_id = get_u16(&p);
  m.source = get_u8(&p);
  m.write_result = get_u8(&p);
  m.left = get_wheel_fits(&p);
  m.right = get_wheel_fits(&p);
  m.valid_mask = get_u8(&p);
  st = calib_data_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- calibration write ---- */

static mbot_proto_status_t calib_write_status(const mbot_msg_calib_write_t *m) {
  return first_error(wheel_fits_status(&m->left), wheel_fits_status(&m->right));
}

size_t mbot_msg_calib_write_encode(const mbot_msg_calib_write_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_CALIB_WRITE_BYTES)) return 0;
  if (calib_write_status(msg) != MBOT_PROTO_OK) return 0;
  uint8_t *p = put_u16(buf, msg->request_id);
  p = put_wheel_fits(p, &msg->left);
  put_wheel_fits(p, &msg->right);
  return MBOT_MSG_CALIB_WRITE_BYTES;
}

mbot_proto_status_t mbot_msg_calib_write_decode(const uint8_t *buf, size_t len, mbot_msg_calib_write_t *msg) {
  mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_CALIB_WRITE_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_calib_write_t m;
  m.request_id = get_u16(&p);
  m.left = get_wheel_fits(&p);
  m.right = get_wheel_fits(&p);
  st = calib_write_status(&m);
  if (st == MBOT_PROTO_OK) *msg = m;
  return st;
}

/* ---- status ---- */

size_t mbot_msg_status_encode(const mbot_msg_status_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_STATUS_BYTES)) return 0;
  if (!calib_source_valid(msg->calib_source) || msg->imu_kind > MBOT_IMU_KIND_BHI160B ||
      msg->imu_load > MBOT_IMU_LOAD_MAX) {
    return 0;
  }
  uint8_t *p = put_i64(buf, msg->utime_us);
  p = put_u64(p, msg->uptime_us);
  p = put_u32(p, msg->loop_period_us);
  p = put_u32(p, msg->loop_period_max_us);
  p = put_u32(p, msg->exec_time_max_us);
  p = put_u32(p, msg->exec_time_max_cycles);
  p = put_u32(p, msg->loop_overruns);
  p = put_u32(p, msg->rx.skipped_bytes);
  p = put_u32(p, msg->rx.bad_length_checksum);
  p = put_u32(p, msg->rx.oversize);
  p = put_u32(p, msg->rx.bad_payload_checksum);
  p = put_u32(p, msg->rx.unknown_topic);
  p = put_u32(p, msg->rx.decode_failures);
  p = put_u32(p, msg->command_timeouts);
  p = put_u32(p, msg->imu_errors);
  p = put_u8(p, msg->fw_version_major);
  p = put_u8(p, msg->fw_version_minor);
  p = put_u8(p, msg->fw_version_patch);
  p = put_u8(p, msg->protocol_version);
  p = put_u8(p, msg->calib_source);
  p = put_bool(p, msg->calib_valid);
  p = put_bool(p, msg->time_synced);
  p = put_u8(p, msg->imu_kind);
  put_u8(p, msg->imu_load);
  return MBOT_MSG_STATUS_BYTES;
}

mbot_proto_status_t mbot_msg_status_decode(const uint8_t *buf, size_t len, mbot_msg_status_t *msg) {
  const mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_STATUS_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_status_t m;
  bool ok = true;
  m.utime_us = get_i64(&p);
  m.uptime_us = get_u64(&p);
  m.loop_period_us = get_u32(&p);
  m.loop_period_max_us = get_u32(&p);
  m.exec_time_max_us = get_u32(&p);
  m.exec_time_max_cycles = get_u32(&p);
  m.loop_overruns = get_u32(&p);
  m.rx.skipped_bytes = get_u32(&p);
  m.rx.bad_length_checksum = get_u32(&p);
  m.rx.oversize = get_u32(&p);
  m.rx.bad_payload_checksum = get_u32(&p);
  m.rx.unknown_topic = get_u32(&p);
  m.rx.decode_failures = get_u32(&p);
  m.command_timeouts = get_u32(&p);
  m.imu_errors = get_u32(&p);
  m.fw_version_major = get_u8(&p);
  m.fw_version_minor = get_u8(&p);
  m.fw_version_patch = get_u8(&p);
  m.protocol_version = get_u8(&p);
  m.calib_source = get_u8(&p);
  m.calib_valid = get_bool(&p, &ok);
  m.time_synced = get_bool(&p, &ok);
  m.imu_kind = get_u8(&p);
  m.imu_load = get_u8(&p);
  if (!ok || !calib_source_valid(m.calib_source) || m.imu_kind > MBOT_IMU_KIND_BHI160B ||
      m.imu_load > MBOT_IMU_LOAD_MAX) {
    return MBOT_PROTO_ERR_RANGE;
  }
  *msg = m;
  return MBOT_PROTO_OK;
}

/* ---- boot banner ---- */

size_t mbot_msg_boot_banner_encode(const mbot_msg_boot_banner_t *msg, uint8_t *buf, size_t cap) {
  if (!encode_args(msg, buf, cap, MBOT_MSG_BOOT_BANNER_BYTES)) return 0;
  const size_t text_len = banner_text_len(msg->text);
  if (text_len == MBOT_BANNER_TEXT_BYTES) return 0;
  uint8_t *p = put_u8(buf, msg->protocol_version);
  p = put_u8(p, msg->fw_version_major);
  p = put_u8(p, msg->fw_version_minor);
  p = put_u8(p, msg->fw_version_patch);
  for (size_t i = 0; i < MBOT_BANNER_TEXT_BYTES; ++i) {
    p = put_u8(p, i < text_len ? (uint8_t)msg->text[i] : 0u);
  }
  return MBOT_MSG_BOOT_BANNER_BYTES;
}

mbot_proto_status_t mbot_msg_boot_banner_decode(const uint8_t *buf, size_t len, mbot_msg_boot_banner_t *msg) {
  const mbot_proto_status_t st = decode_args(buf, len, msg, MBOT_MSG_BOOT_BANNER_BYTES);
  if (st != MBOT_PROTO_OK) return st;
  const uint8_t *p = buf;
  mbot_msg_boot_banner_t m;
  m.protocol_version = get_u8(&p);
  m.fw_version_major = get_u8(&p);
  m.fw_version_minor = get_u8(&p);
  m.fw_version_patch = get_u8(&p);
  for (size_t i = 0; i < MBOT_BANNER_TEXT_BYTES; ++i) m.text[i] = (char)get_u8(&p);
  const size_t text_len = banner_text_len(m.text);
  if (text_len == MBOT_BANNER_TEXT_BYTES) return MBOT_PROTO_ERR_RANGE;
  for (size_t i = text_len; i < MBOT_BANNER_TEXT_BYTES; ++i) {
    if (m.text[i] != '\0') return MBOT_PROTO_ERR_RANGE; /* padding must be NUL */
  }
  *msg = m;
  return MBOT_PROTO_OK;
}
