#include "mbot_app/firmware.h"

#include <string.h>

#include "mbot_app/board.h"
#include "mbot_app/calib_store.h"
#include "mbot_app/version.h"
#include "mbot_protocol/frame.h"
#include "mbot_protocol/topics.h"

#define FRAME_CAP MBOT_FRAME_BYTES(MBOT_MSG_MAX_PAYLOAD_BYTES)
#define PAYLOAD_CAP (FRAME_CAP - MBOT_FRAME_HEADER_BYTES)

/* ---- sending ---- */

/* Frames a payload that an encoder wrote at frame + header (in place) and queues the frame.
 * payload_len 0 means the encoder refused the message: nothing is sent. */
static void send_framed(uint16_t topic, uint8_t frame[FRAME_CAP], size_t payload_len) {
  if (payload_len == 0u) return;
  const size_t n = mbot_frame_encode(topic, frame + MBOT_FRAME_HEADER_BYTES, payload_len, frame, FRAME_CAP);
  if (n > 0u) (void)mbot_board_link_send(frame, n);
}

static int64_t host_time_us(const mbot_firmware_t *fw, uint64_t now_us) {
  return (int64_t)now_us + (fw->time_synced ? fw->time_offset_us : 0);
}

static void send_banner(void) {
  mbot_msg_boot_banner_t m;
  memset(&m, 0, sizeof m);
  m.protocol_version = MBOT_PROTOCOL_VERSION;
  m.fw_version_major = MBOT_FW_VERSION_MAJOR;
  m.fw_version_minor = MBOT_FW_VERSION_MINOR;
  m.fw_version_patch = MBOT_FW_VERSION_PATCH;
  _Static_assert(sizeof MBOT_FW_BANNER_TEXT <= MBOT_BANNER_TEXT_BYTES, "banner text too long");
  memcpy(m.text, MBOT_FW_BANNER_TEXT, sizeof MBOT_FW_BANNER_TEXT);
  uint8_t frame[FRAME_CAP];
  send_framed(MBOT_TOPIC_BOOT_BANNER, frame,
              mbot_msg_boot_banner_encode(&m, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
}

/* Which storage state the calibration in use corresponds to. */
static mbot_calib_source_t calib_source(const mbot_firmware_t *fw) {
  return (fw->calib_valid && fw->calib_status == MBOT_CALIB_OK) ? MBOT_CALIB_SOURCE_STORED : MBOT_CALIB_SOURCE_DEFAULTS;
}

static void send_calib_data(const mbot_firmware_t *fw, uint16_t request_id, mbot_calib_write_result_t result) {
  mbot_msg_calib_data_t m;
  m.request_id = request_id;
  m.source = calib_source(fw);
  m.write_result = result;
  mbot_telemetry_fits(&fw->calib, &m.left, &m.right, &m.valid_mask);
  uint8_t frame[FRAME_CAP];
  send_framed(MBOT_TOPIC_CALIB_DATA, frame,
              mbot_msg_calib_data_encode(&m, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
}

static void send_status(const mbot_firmware_t *fw, uint64_t now_us) {
  const mbot_msg_status_t m = mbot_fw_status(fw, now_us);
  uint8_t frame[FRAME_CAP];
  send_framed(MBOT_TOPIC_STATUS, frame, mbot_msg_status_encode(&m, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
}

static void publish_telemetry(const mbot_firmware_t *fw, uint64_t now_us) {
  const int64_t utime = host_time_us(fw, now_us);
  uint8_t frame[FRAME_CAP];
  const mbot_msg_odometry_t odo = mbot_telemetry_odometry(&fw->drive, utime);
  send_framed(MBOT_TOPIC_ODOMETRY, frame, mbot_msg_odometry_encode(&odo, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
  const mbot_msg_encoders_t enc = mbot_telemetry_encoders(&fw->ticks, utime);
  send_framed(MBOT_TOPIC_ENCODERS, frame, mbot_msg_encoders_encode(&enc, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
  if (fw->imu_ok) {
    const mbot_msg_imu_t imu = mbot_telemetry_imu(&fw->imu, fw->imu_yaw_rad, utime);
    send_framed(MBOT_TOPIC_IMU, frame, mbot_msg_imu_encode(&imu, frame + MBOT_FRAME_HEADER_BYTES, PAYLOAD_CAP));
  }
}

/* ---- calibration in use ---- */

/* (Re)builds the drive for the current calibration, keeping the pose. Stops the motors: the
 * watchdog starts over without a command. */
static void drive_rebuild(mbot_firmware_t *fw) {
  const mbot_pose2_t pose = fw->drive.pose;
  (void)mbot_drive_init(&fw->drive, &fw->drive_config, fw->calib_valid ? &fw->calib : NULL);
  fw->drive.pose = pose;
}

/* A new calibration from a calib write or a finished sweep: check, use, store, answer. */
static void calibration_offer(mbot_firmware_t *fw, const mbot_calibration_t *c, uint16_t request_id) {
  if (!mbot_calibration_is_valid(c)) {
    send_calib_data(fw, request_id, MBOT_CALIB_WRITE_REJECTED);
    return;
  }
  fw->calib = *c;
  fw->calib_valid = true;
  drive_rebuild(fw);
  const bool stored = mbot_calib_store_save(c);
  /* calib_status now describes the record behind the calibration in use. */
  fw->calib_status = stored ? MBOT_CALIB_OK : MBOT_CALIB_NO_DEVICE;
  send_calib_data(fw, request_id, stored ? MBOT_CALIB_WRITE_ACCEPTED : MBOT_CALIB_WRITE_STORAGE_FAILED);
}

static bool sweep_running(const mbot_firmware_t *fw) { return fw->sweep.state == MBOT_CALIB_SWEEP_RUNNING; }

static void sweep_finish(mbot_firmware_t *fw) {
  if (fw->sweep.state == MBOT_CALIB_SWEEP_DONE) {
    calibration_offer(fw, &fw->sweep.result, fw->sweep_request_id);
  } else {
    send_calib_data(fw, fw->sweep_request_id, MBOT_CALIB_WRITE_REJECTED);
  }
  mbot_board_set_duty(0.0f, 0.0f);
  mbot_calib_sweep_init(&fw->sweep);
}

static void sweep_begin(mbot_firmware_t *fw, uint16_t request_id) {
  if (sweep_running(fw)) return;
  const mbot_calib_sweep_params_t params = mbot_calib_sweep_default_params();
  const mbot_calib_fit_params_t fit = mbot_calib_fit_default_params();
  if (mbot_calib_sweep_start(&fw->sweep, &params, &fit, &fw->drive_config.left_encoder,
                             &fw->drive_config.right_encoder) != MBOT_OK) {
    send_calib_data(fw, request_id, MBOT_CALIB_WRITE_REJECTED);
    return;
  }
  fw->sweep_request_id = request_id;
  mbot_drive_stop(&fw->drive);
}

/* ---- boot ---- */

bool mbot_fw_boot(mbot_firmware_t *fw, const mbot_fw_boot_info_t *info, uint64_t now_us) {
  if (fw == NULL || info == NULL || info->loop_period_us == 0u || info->cpu_hz < 1000000u) {
    return false;
  }
  memset(fw, 0, sizeof *fw);
  fw->info = *info;
  mbot_board_set_duty(0.0f, 0.0f);
  fw->drive_config = mbot_drive_default_config();
  fw->calib_status = mbot_calib_store_load(&fw->calib);
  fw->calib_valid = fw->calib_status == MBOT_CALIB_OK;
  if (!fw->calib_valid) fw->calib = mbot_calibration_default();
  if (mbot_drive_init(&fw->drive, &fw->drive_config, fw->calib_valid ? &fw->calib : NULL) != MBOT_OK) {
    return false;
  }
  mbot_calib_sweep_init(&fw->sweep);
  mbot_parser_init(&fw->parser);
  mbot_tick_totals_init(&fw->ticks);
  mbot_exec_stats_reset(&fw->exec);
  fw->next_status_us = now_us + MBOT_FW_STATUS_PERIOD_US;

  mbot_fw_announce(fw, now_us);
  return true;
}

void mbot_fw_announce(const mbot_firmware_t *fw, uint64_t now_us) {
  send_banner();
  send_calib_data(fw, 0u, MBOT_CALIB_WRITE_NONE);
  send_status(fw, now_us);
}

/* ---- receiving ---- */

static void dispatch(mbot_firmware_t *fw, const mbot_frame_view_t *f, uint64_t now_us) {
  const uint8_t *p = f->payload;
  const size_t n = f->payload_len;
  mbot_proto_status_t st = MBOT_PROTO_OK;
  switch (f->topic) {
    case MBOT_TOPIC_TIMESYNC: {
      mbot_msg_timesync_t m;
      st = mbot_msg_timesync_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      fw->time_offset_us = m.utime_us - (int64_t)now_us;
      fw->time_synced = true;
      break;
    }
    case MBOT_TOPIC_VELOCITY_CMD: {
      mbot_msg_velocity_cmd_t m;
      st = mbot_msg_velocity_cmd_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      if (sweep_running(fw)) {
        fw->ignored_commands += 1u;
        break;
      }
      (void)mbot_drive_command(&fw->drive, MBOT_DRIVE_CMD_BODY_VEL, m.trans_v_mps, m.angular_v_radps, now_us);
      break;
    }
    case MBOT_TOPIC_WHEEL_SPEED_CMD: {
      mbot_msg_wheel_speed_cmd_t m;
      st = mbot_msg_wheel_speed_cmd_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      if (sweep_running(fw)) {
        fw->ignored_commands += 1u;
        break;
      }
      (void)mbot_drive_command(&fw->drive, MBOT_DRIVE_CMD_WHEEL_VEL, m.left_mps, m.right_mps, now_us);
      break;
    }
    case MBOT_TOPIC_WHEEL_DUTY_CMD: {
      mbot_msg_wheel_duty_cmd_t m;
      st = mbot_msg_wheel_duty_cmd_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      if (sweep_running(fw)) {
        mbot_calib_sweep_abort(&fw->sweep);
        sweep_finish(fw);
      }
      (void)mbot_drive_command(&fw->drive, MBOT_DRIVE_CMD_WHEEL_DUTY, m.left_duty, m.right_duty, now_us);
      break;
    }
    case MBOT_TOPIC_RESET_ODOMETRY: {
      mbot_msg_reset_odometry_t m;
      st = mbot_msg_reset_odometry_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      const mbot_pose2_t pose = {m.x_m, m.y_m, m.theta_rad};
      (void)mbot_drive_set_pose(&fw->drive, pose);
      break;
    }
    case MBOT_TOPIC_CALIB_REQUEST: {
      mbot_msg_calib_request_t m;
      st = mbot_msg_calib_request_decode(p, n, &m);
      if (st == MBOT_PROTO_OK) send_calib_data(fw, m.request_id, MBOT_CALIB_WRITE_NONE);
      break;
    }
    case MBOT_TOPIC_CALIB_WRITE: {
      mbot_msg_calib_write_t m;
      st = mbot_msg_calib_write_decode(p, n, &m);
      if (st != MBOT_PROTO_OK) break;
      const mbot_calibration_t c = mbot_telemetry_calibration_from(&m.left, &m.right);
      calibration_offer(fw, &c, m.request_id);
      break;
    }
    case MBOT_FW_TOPIC_CALIB_RUN: {
      mbot_msg_calib_request_t m;
      st = mbot_msg_calib_request_decode(p, n, &m);
      if (st == MBOT_PROTO_OK) sweep_begin(fw, m.request_id);
      break;
    }
    default: break; /* unknown topics are counted by the parser; our own outbound topics are ignored */
  }
  if (st != MBOT_PROTO_OK) fw->decode_failures += 1u;
}

void mbot_fw_receive(mbot_firmware_t *fw, const uint8_t *bytes, size_t n, uint64_t now_us) {
  size_t used = 0u;
  mbot_frame_view_t frame;
  while (mbot_parser_feed(&fw->parser, bytes, n, &used, &frame)) {
    bytes += used;
    n -= used;
    dispatch(fw, &frame, now_us);
  }
}

/* ---- the loop ---- */

void mbot_fw_loop(mbot_firmware_t *fw, uint64_t now_us) {
  const float nominal_dt_s = (float)fw->info.loop_period_us * 1e-6f;
  float dt_s = nominal_dt_s;
  if (fw->loop_started) {
    /* Clamped to 32 bits (71 minutes) before the float conversion: a 64-bit integer to float
     * conversion would pull double-precision routines into the M0+ build. */
    const uint64_t interval64_us = now_us - fw->last_loop_us;
    const uint32_t interval_us = interval64_us > UINT32_MAX ? UINT32_MAX : (uint32_t)interval64_us;
    if (interval_us > fw->loop_interval_max_us) fw->loop_interval_max_us = interval_us;
    dt_s = (float)interval_us * 1e-6f;
  }
  fw->loop_started = true;
  fw->last_loop_us = now_us;

  int32_t left = 0;
  int32_t right = 0;
  mbot_board_read_encoders(&left, &right);
  mbot_tick_totals_update(&fw->ticks, &fw->drive_config, left, right, now_us);

  fw->imu_ok = false;
  if (fw->info.imu_present) {
    fw->imu_ok = mbot_board_read_imu(&fw->imu);
    if (fw->imu_ok) {
      fw->imu_yaw_rad = mbot_wrap_angle(fw->imu_yaw_rad + fw->imu.gyro_radps[2] * dt_s);
    } else {
      fw->imu_errors += 1u;
    }
  }

  const mbot_drive_inputs_t in = {left, right, fw->imu.gyro_radps[2], fw->imu_ok, dt_s, now_us};
  (void)mbot_drive_step(&fw->drive, &in);
  if (sweep_running(fw)) {
    float duty = 0.0f;
    const mbot_calib_sweep_state_t state = mbot_calib_sweep_step(&fw->sweep, left, right, dt_s, &duty);
    mbot_board_set_duty(duty, duty);
    if (state != MBOT_CALIB_SWEEP_RUNNING) sweep_finish(fw);
  } else {
    mbot_board_set_duty(fw->drive.left_duty, fw->drive.right_duty);
  }

  publish_telemetry(fw, now_us);
  if (now_us >= fw->next_status_us) {
    send_status(fw, now_us);
    while (fw->next_status_us <= now_us) fw->next_status_us += MBOT_FW_STATUS_PERIOD_US;
  }
}

void mbot_fw_note_loop_cycles(mbot_firmware_t *fw, uint32_t cycles) {
  mbot_exec_stats_add(&fw->exec, cycles);
  const uint64_t period_cycles = (uint64_t)fw->info.loop_period_us * (fw->info.cpu_hz / 1000000u);
  if (cycles > period_cycles) fw->loop_overruns += 1u;
}

mbot_led_code_t mbot_fw_led_code(const mbot_firmware_t *fw) {
  const bool imu_found = fw->info.imu_kind != MBOT_IMU_KIND_NONE;
  return mbot_led_select(!imu_found, imu_found && !fw->info.imu_present, fw->calib_status == MBOT_CALIB_NO_DEVICE,
                         !fw->calib_valid, sweep_running(fw));
}

mbot_msg_status_t mbot_fw_status(const mbot_firmware_t *fw, uint64_t now_us) {
  mbot_msg_status_t m;
  memset(&m, 0, sizeof m);
  const uint32_t cycles_per_us = fw->info.cpu_hz / 1000000u;
  m.utime_us = host_time_us(fw, now_us);
  m.uptime_us = now_us;
  m.loop_period_us = fw->info.loop_period_us;
  m.loop_period_max_us = fw->loop_interval_max_us;
  m.exec_time_max_cycles = fw->exec.max_cycles;
  m.exec_time_max_us = (fw->exec.max_cycles + cycles_per_us - 1u) / cycles_per_us;
  m.loop_overruns = fw->loop_overruns;
  m.rx.skipped_bytes = fw->parser.stats.skipped_bytes;
  m.rx.bad_length_checksum = fw->parser.stats.bad_length_checksum;
  m.rx.oversize = fw->parser.stats.oversize;
  m.rx.bad_payload_checksum = fw->parser.stats.bad_payload_checksum;
  m.rx.unknown_topic = fw->parser.stats.unknown_topic;
  m.rx.decode_failures = fw->decode_failures;
  m.command_timeouts = fw->drive.timeouts;
  m.imu_errors = fw->imu_errors;
  m.fw_version_major = MBOT_FW_VERSION_MAJOR;
  m.fw_version_minor = MBOT_FW_VERSION_MINOR;
  m.fw_version_patch = MBOT_FW_VERSION_PATCH;
  m.protocol_version = MBOT_PROTOCOL_VERSION;
  m.calib_source = calib_source(fw);
  m.calib_valid = fw->calib_valid;
  m.time_synced = fw->time_synced;
  m.imu_kind = fw->info.imu_kind;
  m.imu_load = fw->info.imu_load;
  return m;
}
