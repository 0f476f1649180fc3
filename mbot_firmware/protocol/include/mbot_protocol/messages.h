/* Payloads of the serial protocol: one struct per topic (topics.h), each with
 *     size_t mbot_msg_X_encode(const mbot_msg_X_t *msg, uint8_t *buf, size_t cap);
 *     mbot_proto_status_t mbot_msg_X_decode(const uint8_t *buf, size_t len, mbot_msg_X_t *msg);
 *
 * Wire format: the fields in the order declared here, packed (no padding), little-endian;
 * integers in two's complement, float as IEEE-754 binary32, bool as one byte 0 or 1. Enum
 * values travel as one byte and are held in uint8_t fields, so a C++ caller never has to hold
 * an out-of-range enum (undefined there) while checking one. Structs are encoded field by field, never copied, so compiler padding and host
 * endianness never reach the wire. Every payload has a fixed size, MBOT_MSG_X_BYTES.
 *
 * Validation, the same on both sides: every float must be finite, bools 0 or 1, enums one of
 * their values; duties lie in [-1, 1]; banner text is printable ASCII, NUL-terminated and
 * NUL-padded. decode refuses a wrong length (MBOT_PROTO_ERR_LENGTH) or content breaking these
 * rules and then leaves *msg untouched. encode returns the payload length, or 0 (writing
 * nothing) for NULL pointers, cap < MBOT_MSG_X_BYTES, or a message decode would refuse, so a
 * peer never receives what it must reject. A payload that decodes re-encodes to the same bytes.
 *
 * Time: utime_us fields are microseconds on the host's clock (Unix epoch, as LCM utimes). The
 * firmware keeps offset_us = timesync.utime_us - (its clock when the timesync frame completed)
 * from the latest MBOT_TOPIC_TIMESYNC and stamps each message with its clock + offset_us; until
 * the first timesync after boot it stamps its bare clock (uptime), and status.time_synced says
 * which. See README.md for the error budget. */
#ifndef MBOT_PROTOCOL_MESSAGES_H
#define MBOT_PROTOCOL_MESSAGES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Raised whenever a payload layout or meaning changes; carried by the banner and the status. */
#define MBOT_PROTOCOL_VERSION 2u

typedef enum mbot_proto_status {
  MBOT_PROTO_OK = 0,
  MBOT_PROTO_ERR_NULL = 1,      /* a required pointer was NULL */
  MBOT_PROTO_ERR_LENGTH = 2,    /* payload length is not the message's size */
  MBOT_PROTO_ERR_NONFINITE = 3, /* a float was NaN or infinite */
  MBOT_PROTO_ERR_RANGE = 4      /* a bool, enum, duty or text byte outside its allowed values */
} mbot_proto_status_t;

/* Short constant English name, e.g. "wrong payload length"; never NULL. */
const char *mbot_proto_status_str(mbot_proto_status_t status);

/* ---- MBOT_TOPIC_TIMESYNC (201), host -> firmware ---- */
#define MBOT_MSG_TIMESYNC_BYTES 8u
typedef struct mbot_msg_timesync {
  int64_t utime_us; /* host clock when the frame's last byte reaches the firmware (best estimate) */
} mbot_msg_timesync_t;

/* ---- MBOT_TOPIC_ODOMETRY (210), firmware -> host ---- */
#define MBOT_MSG_ODOMETRY_BYTES 20u
typedef struct mbot_msg_odometry {
  int64_t utime_us;
  float x_m;       /* odometry frame: x forward at reset */
  float y_m;       /* y left */
  float theta_rad; /* counter-clockwise, wrapped to (-pi, pi] */
} mbot_msg_odometry_t;

/* ---- MBOT_TOPIC_RESET_ODOMETRY (211), host -> firmware ---- */
#define MBOT_MSG_RESET_ODOMETRY_BYTES 12u
typedef struct mbot_msg_reset_odometry {
  float x_m;
  float y_m;
  float theta_rad;
} mbot_msg_reset_odometry_t;

/* ---- MBOT_TOPIC_VELOCITY_CMD (214), host -> firmware ---- */
#define MBOT_MSG_VELOCITY_CMD_BYTES 16u
typedef struct mbot_msg_velocity_cmd {
  int64_t utime_us;
  float trans_v_mps;     /* forward */
  float angular_v_radps; /* counter-clockwise */
} mbot_msg_velocity_cmd_t;

/* ---- MBOT_TOPIC_IMU (220), firmware -> host ---- */
#define MBOT_MSG_IMU_BYTES 60u
typedef struct mbot_msg_imu {
  int64_t utime_us;
  float gyro_radps[3];    /* x, y, z */
  float accel_mps2[3];    /* x, y, z */
  float mag_ut[3];        /* x, y, z; 0 without a magnetometer */
  float tb_angles_rad[3]; /* Tait-Bryan roll, pitch, yaw */
  float temp_c;
} mbot_msg_imu_t;

/* ---- MBOT_TOPIC_ENCODERS (221), firmware -> host ---- */
#define MBOT_MSG_ENCODERS_BYTES 36u
typedef struct mbot_msg_encoders {
  int64_t utime_us;
  int64_t left_ticks; /* cumulative, polarity applied: positive drives the robot forward */
  int64_t right_ticks;
  int32_t left_delta_ticks; /* since the previous encoders message */
  int32_t right_delta_ticks;
  uint32_t delta_time_us; /* firmware time since the previous encoders message */
} mbot_msg_encoders_t;

/* ---- MBOT_TOPIC_WHEEL_DUTY_CMD (230), host -> firmware ---- */
#define MBOT_MSG_WHEEL_DUTY_CMD_BYTES 16u
typedef struct mbot_msg_wheel_duty_cmd {
  int64_t utime_us;
  float left_duty; /* in [-1, 1]; positive drives the robot forward */
  float right_duty;
} mbot_msg_wheel_duty_cmd_t;

/* ---- MBOT_TOPIC_WHEEL_SPEED_CMD (231), host -> firmware ---- */
#define MBOT_MSG_WHEEL_SPEED_CMD_BYTES 16u
typedef struct mbot_msg_wheel_speed_cmd {
  int64_t utime_us;
  float left_mps; /* wheel surface speed; positive drives the robot forward */
  float right_mps;
} mbot_msg_wheel_speed_cmd_t;

/* ---- Calibration: speed [m/s] = slope * duty + intercept_mps per wheel and direction, the
 * convention of mbot_core/calibration.h (forward fit for duty > 0, backward for duty < 0). ---- */
typedef struct mbot_msg_fit {
  float slope; /* m/s per unit duty */
  float intercept_mps;
} mbot_msg_fit_t;

typedef struct mbot_msg_wheel_fits {
  mbot_msg_fit_t forward;
  mbot_msg_fit_t backward;
} mbot_msg_wheel_fits_t;

typedef enum mbot_calib_source {
  MBOT_CALIB_SOURCE_DEFAULTS = 0, /* the compiled-in defaults (nothing valid stored) */
  MBOT_CALIB_SOURCE_STORED = 1    /* loaded from, or just written to, non-volatile storage */
} mbot_calib_source_t;

typedef enum mbot_calib_write_result {
  MBOT_CALIB_WRITE_NONE = 0,          /* not a reply to a write */
  MBOT_CALIB_WRITE_ACCEPTED = 1,      /* in use and stored */
  MBOT_CALIB_WRITE_REJECTED = 2,      /* failed the firmware's validity check; nothing changed */
  MBOT_CALIB_WRITE_STORAGE_FAILED = 3 /* in use, but storing it failed: lost at reboot */
} mbot_calib_write_result_t;

/* valid_mask bits of mbot_msg_calib_data_t: which fits passed the firmware's validity check. */
#define MBOT_CALIB_VALID_LEFT_FORWARD 0x01u
#define MBOT_CALIB_VALID_LEFT_BACKWARD 0x02u
#define MBOT_CALIB_VALID_RIGHT_FORWARD 0x04u
#define MBOT_CALIB_VALID_RIGHT_BACKWARD 0x08u
#define MBOT_CALIB_VALID_ALL 0x0Fu

/* ---- MBOT_TOPIC_CALIB_REQUEST (300), host -> firmware; answered by one calib data ---- */
#define MBOT_MSG_CALIB_REQUEST_BYTES 2u
typedef struct mbot_msg_calib_request {
  uint16_t request_id; /* echoed in the reply; the host picks non-zero ids */
} mbot_msg_calib_request_t;

/* ---- MBOT_TOPIC_CALIB_DATA (301), firmware -> host ---- */
#define MBOT_MSG_CALIB_DATA_BYTES 37u
typedef struct mbot_msg_calib_data {
  uint16_t request_id;        /* of the request or write answered; 0 if unsolicited */
  uint8_t source;             /* an mbot_calib_source_t */
  uint8_t write_result;       /* an mbot_calib_write_result_t */
  mbot_msg_wheel_fits_t left; /* the fits in use after the request or write */
  mbot_msg_wheel_fits_t right;
  uint8_t valid_mask; /* MBOT_CALIB_VALID_* bits; no other bit may be set */
} mbot_msg_calib_data_t;

/* ---- MBOT_TOPIC_CALIB_WRITE (302), host -> firmware; answered by one calib data ---- */
#define MBOT_MSG_CALIB_WRITE_BYTES 34u
typedef struct mbot_msg_calib_write {
  uint16_t request_id;
  mbot_msg_wheel_fits_t left;
  mbot_msg_wheel_fits_t right;
} mbot_msg_calib_write_t;

/* ---- MBOT_TOPIC_STATUS (310), firmware -> host, periodically (about 1 Hz) ---- */
/* The firmware's own parser counters for the host -> firmware direction (parser.h). */
typedef struct mbot_msg_rx_errors {
  uint32_t skipped_bytes;
  uint32_t bad_length_checksum;
  uint32_t oversize;
  uint32_t bad_payload_checksum;
  uint32_t unknown_topic;
  uint32_t decode_failures; /* frames whose payload failed to decode */
} mbot_msg_rx_errors_t;

/* Which IMU the firmware found at boot (status.imu_kind). */
#define MBOT_IMU_KIND_NONE 0u
#define MBOT_IMU_KIND_ICM20948 1u
#define MBOT_IMU_KIND_BHI160B 2u
/* Whether it is in use (status.imu_load): 0 in use; for a BHI160B the start-up step that failed,
 * the values of mbot_app/bhi160b.h's mbot_bhi160b_result_t: 1 not found, 2 no patch in this
 * build, 3 patch invalid, 4 patch for another ROM, 5 upload CRC mismatch, 6 patch did not start,
 * 7 sensor configuration failed, 8 I2C error. */
#define MBOT_IMU_LOAD_OK 0u
#define MBOT_IMU_LOAD_MAX 8u

/* Short English names: "BHI160B"; "upload CRC mismatch" ("in use" for 0). Never NULL ("unknown"
 * outside the ranges). */
const char *mbot_imu_kind_str(uint8_t imu_kind);
const char *mbot_imu_load_str(uint8_t imu_load);

#define MBOT_MSG_STATUS_BYTES 77u
typedef struct mbot_msg_status {
  int64_t utime_us;              /* host clock once time_synced, else equal to uptime_us */
  uint64_t uptime_us;            /* firmware clock since boot */
  uint32_t loop_period_us;       /* configured control-loop period */
  uint32_t loop_period_max_us;   /* longest measured interval between loop starts, since boot */
  uint32_t exec_time_max_us;     /* worst-case execution time of one loop, since boot */
  uint32_t exec_time_max_cycles; /* the same worst case in CPU cycles */
  uint32_t loop_overruns;        /* loops whose execution took longer than loop_period_us */
  mbot_msg_rx_errors_t rx;
  uint32_t command_timeouts; /* times the command watchdog stopped the motors */
  uint32_t imu_errors;       /* failed IMU reads */
  uint8_t fw_version_major;
  uint8_t fw_version_minor;
  uint8_t fw_version_patch;
  uint8_t protocol_version; /* MBOT_PROTOCOL_VERSION the firmware was built with */
  uint8_t calib_source;     /* an mbot_calib_source_t: the calibration in use */
  bool calib_valid;         /* the calibration in use passed the validity check */
  bool time_synced;         /* a timesync arrived since boot */
  uint8_t imu_kind;         /* MBOT_IMU_KIND_* */
  uint8_t imu_load;         /* MBOT_IMU_LOAD_OK or why the IMU is not in use (above) */
} mbot_msg_status_t;

/* ---- MBOT_TOPIC_BOOT_BANNER (311), firmware -> host, once after every boot ---- */
#define MBOT_BANNER_TEXT_BYTES 32u
#define MBOT_MSG_BOOT_BANNER_BYTES (4u + MBOT_BANNER_TEXT_BYTES)
typedef struct mbot_msg_boot_banner {
  uint8_t protocol_version;
  uint8_t fw_version_major;
  uint8_t fw_version_minor;
  uint8_t fw_version_patch;
  /* Printable ASCII (0x20-0x7E) ending in NUL, e.g. "mbot-botlab 0.1.0 rp2040": at most
   * MBOT_BANNER_TEXT_BYTES - 1 characters. encode sends NUL after the text whatever the array
   * holds there; decode requires it. */
  char text[MBOT_BANNER_TEXT_BYTES];
} mbot_msg_boot_banner_t;

/* The largest payload of any message above: a sender's buffer of
 * MBOT_FRAME_BYTES(MBOT_MSG_MAX_PAYLOAD_BYTES) holds any frame of this protocol. */
#define MBOT_MSG_MAX_PAYLOAD_BYTES MBOT_MSG_STATUS_BYTES

size_t mbot_msg_timesync_encode(const mbot_msg_timesync_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_timesync_decode(const uint8_t *buf, size_t len, mbot_msg_timesync_t *msg);

size_t mbot_msg_odometry_encode(const mbot_msg_odometry_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_odometry_decode(const uint8_t *buf, size_t len, mbot_msg_odometry_t *msg);

size_t mbot_msg_reset_odometry_encode(const mbot_msg_reset_odometry_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_reset_odometry_decode(const uint8_t *buf, size_t len, mbot_msg_reset_odometry_t *msg);

size_t mbot_msg_velocity_cmd_encode(const mbot_msg_velocity_cmd_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_velocity_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_velocity_cmd_t *msg);

size_t mbot_msg_imu_encode(const mbot_msg_imu_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_imu_decode(const uint8_t *buf, size_t len, mbot_msg_imu_t *msg);

size_t mbot_msg_encoders_encode(const mbot_msg_encoders_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_encoders_decode(const uint8_t *buf, size_t len, mbot_msg_encoders_t *msg);

size_t mbot_msg_wheel_duty_cmd_encode(const mbot_msg_wheel_duty_cmd_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_wheel_duty_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_wheel_duty_cmd_t *msg);

size_t mbot_msg_wheel_speed_cmd_encode(const mbot_msg_wheel_speed_cmd_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_wheel_speed_cmd_decode(const uint8_t *buf, size_t len, mbot_msg_wheel_speed_cmd_t *msg);

size_t mbot_msg_calib_request_encode(const mbot_msg_calib_request_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_calib_request_decode(const uint8_t *buf, size_t len, mbot_msg_calib_request_t *msg);

size_t mbot_msg_calib_data_encode(const mbot_msg_calib_data_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_calib_data_decode(const uint8_t *buf, size_t len, mbot_msg_calib_data_t *msg);

size_t mbot_msg_calib_write_encode(const mbot_msg_calib_write_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_calib_write_decode(const uint8_t *buf, size_t len, mbot_msg_calib_write_t *msg);

size_t mbot_msg_status_encode(const mbot_msg_status_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_status_decode(const uint8_t *buf, size_t len, mbot_msg_status_t *msg);

size_t mbot_msg_boot_banner_encode(const mbot_msg_boot_banner_t *msg, uint8_t *buf, size_t cap);
mbot_proto_status_t mbot_msg_boot_banner_decode(const uint8_t *buf, size_t len, mbot_msg_boot_banner_t *msg);

#ifdef __cplusplus
}
#endif

#endif
