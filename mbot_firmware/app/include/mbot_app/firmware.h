/* The firmware's behaviour between the board's interrupts and the portable core: what happens at
 * boot, on each received frame, and in each control-loop iteration. Hardware is reached only
 * through the board seam (board.h); time and cycle counts are passed in, so host tests drive it
 * on a simulated clock.
 *
 * Boot (mbot_fw_boot): loads the calibration record from storage. Valid -> closed loop with
 * feedforward (calib_source STORED, calib_valid true). Anything else (blank, damaged, implausible,
 * storage missing) -> feedback-only wheel control (PD_ONLY) and calib_source DEFAULTS,
 * calib_valid false; the reason is kept in calib_status. Then sends, in this order: boot banner,
 * calib data (unsolicited, request_id 0) and one status message. Motors are stopped.
 *
 * Frames (mbot_fw_receive), by topic:
 *   timesync        time offset for every later utime (protocol messages.h)
 *   velocity_cmd, wheel_speed_cmd, wheel_duty_cmd
 *                   drive commands; each feeds the 0.5 s command watchdog
 *   reset_odometry  sets the pose
 *   calib_request   answered by calib data
 *   calib_write     validated (REJECTED if implausible, nothing changes), stored, put in use
 *                   (ACCEPTED, or STORAGE_FAILED if the storage write or read-back failed)
 *   MBOT_FW_TOPIC_CALIB_RUN (303, payload = calib_request)
 *                   starts calibration mode (calib_sweep.h). While it runs, velocity and wheel
 *                   speed commands are ignored; a wheel duty command aborts it. At the end the
 *                   result is stored and put in use as for calib_write and reported in a calib
 *                   data reply with the run's request_id (REJECTED if the sweep failed or was
 *                   aborted).
 *   anything else   counted (unknown topic / decode failure), otherwise ignored.
 *
 * Loop (mbot_fw_loop): reads encoders and IMU, runs the drive (or the calibration sweep), sets
 * the duties, then publishes odometry, encoders and IMU every iteration and status every
 * MBOT_FW_STATUS_PERIOD_US. */
#ifndef MBOT_APP_FIRMWARE_H
#define MBOT_APP_FIRMWARE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mbot_app/calib_record.h"
#include "mbot_app/calib_sweep.h"
#include "mbot_app/drive.h"
#include "mbot_app/led_pattern.h"
#include "mbot_app/loop_timing.h"
#include "mbot_app/telemetry.h"
#include "mbot_protocol/parser.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Start calibration mode. Not (yet) in mbot_protocol/topics.h: a firmware extension in the
 * protocol's free range, payload encoded as mbot_msg_calib_request_t. */
#define MBOT_FW_TOPIC_CALIB_RUN 303u

#define MBOT_FW_STATUS_PERIOD_US 1000000u

typedef struct mbot_fw_boot_info {
  uint32_t loop_period_us; /* the board's control-loop period */
  uint32_t cpu_hz;         /* clock of the cycle counts given to mbot_fw_note_loop_cycles */
  bool imu_present;        /* an IMU is in use: read it every loop */
  uint8_t imu_kind;        /* MBOT_IMU_KIND_* (mbot_protocol/messages.h): which one was found */
  uint8_t imu_load;        /* MBOT_IMU_LOAD_OK, or why the one found is not in use */
} mbot_fw_boot_info_t;

typedef struct mbot_firmware {
  mbot_fw_boot_info_t info;
  mbot_drive_config_t drive_config;
  mbot_drive_t drive;
  mbot_calibration_t calib; /* in use for feedforward when calib_valid */
  bool calib_valid;
  mbot_calib_status_t calib_status; /* result of the boot-time load */
  mbot_calib_sweep_t sweep;
  uint16_t sweep_request_id;
  mbot_parser_t parser;
  uint32_t decode_failures;
  uint32_t ignored_commands; /* motion commands ignored during calibration */
  int64_t time_offset_us;
  bool time_synced;
  mbot_tick_totals_t ticks;
  mbot_board_imu_t imu;
  bool imu_ok; /* the last read succeeded */
  uint32_t imu_errors;
  float imu_yaw_rad; /* integrated gyro z */
  uint64_t last_loop_us;
  bool loop_started;
  uint32_t loop_interval_max_us;
  mbot_exec_stats_t exec;
  uint32_t loop_overruns;
  uint64_t next_status_us;
} mbot_firmware_t;

/* Boot as described above at time now_us. False only for an invalid boot_info (no messages sent). */
bool mbot_fw_boot(mbot_firmware_t *fw, const mbot_fw_boot_info_t *info, uint64_t now_us);

/* Sends banner, calib data and status again, as at boot: for a host that opened the link after
 * boot (the board calls it when a USB host raises DTR on the data function). */
void mbot_fw_announce(const mbot_firmware_t *fw, uint64_t now_us);

/* Bytes received from the host at now_us: parsed and dispatched frame by frame. */
void mbot_fw_receive(mbot_firmware_t *fw, const uint8_t *bytes, size_t n, uint64_t now_us);

/* One control-loop iteration starting at now_us. */
void mbot_fw_loop(mbot_firmware_t *fw, uint64_t now_us);

/* Execution time of the last iteration in CPU cycles (measured by the board around
 * mbot_fw_loop); folded into the worst case the status message reports. */
void mbot_fw_note_loop_cycles(mbot_firmware_t *fw, uint32_t cycles);

/* What the LED shows now (led_pattern.h). */
mbot_led_code_t mbot_fw_led_code(const mbot_firmware_t *fw);

/* The status message as it would be sent at now_us. */
mbot_msg_status_t mbot_fw_status(const mbot_firmware_t *fw, uint64_t now_us);

#ifdef __cplusplus
}
#endif

#endif
