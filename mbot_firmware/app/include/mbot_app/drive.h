/* One iteration of the firmware's wheel control loop, with no hardware in it: encoder counts and
 * the gyro rate in, wheel duties out, odometry and the command watchdog in between. The board
 * calls mbot_drive_step from its fixed-rate timer loop and applies the duties to the motors.
 *
 * Promises:
 *  - Motors stop (duty exactly 0) at start-up until the first command, when no command arrived
 *    for config.command_timeout_us (0.5 s, mbot_core/watchdog.h), and after mbot_drive_stop.
 *    A stop also resets both wheel controllers, so the next command starts from rest.
 *  - With no valid calibration (calib == NULL at init) the wheel controllers run feedback only
 *    (MBOT_WHEEL_MODE_PD_ONLY): velocity commands still drive the robot, with the steady-state
 *    error of a proportional loop, and never through a feedforward built on bad fits. The
 *    effective mode is in drive->wheel_mode for the status message.
 *  - Commands are refused (MBOT_ERR_NONFINITE) if not finite; refused commands neither move the
 *    robot nor feed the watchdog.
 *  - Wheel speed setpoints are limited to config.max_wheel_mps keeping the path's curvature
 *    (mbot_limit_wheel_speeds); open-loop duty commands are clamped to [-1, 1].
 *  - Odometry integrates every step; with a valid gyro sample the heading change is chosen by
 *    gyrodometry (mbot_core/gyrodometry.h), else it is the wheels' own. */
#ifndef MBOT_APP_DRIVE_H
#define MBOT_APP_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "mbot_core/calibration.h"
#include "mbot_core/common.h"
#include "mbot_core/encoder.h"
#include "mbot_core/gyrodometry.h"
#include "mbot_core/odometry.h"
#include "mbot_core/watchdog.h"
#include "mbot_core/wheel_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mbot_drive_command_kind {
  MBOT_DRIVE_CMD_NONE = 0,      /* stopped */
  MBOT_DRIVE_CMD_BODY_VEL = 1,  /* a = v [m/s], b = w [rad/s] */
  MBOT_DRIVE_CMD_WHEEL_VEL = 2, /* a = left, b = right wheel speed [m/s] */
  MBOT_DRIVE_CMD_WHEEL_DUTY = 3 /* a = left, b = right duty in [-1, 1], open loop */
} mbot_drive_command_kind_t;

typedef struct mbot_drive_config {
  mbot_encoder_params_t left_encoder;
  mbot_encoder_params_t right_encoder;
  mbot_wheel_controller_params_t wheel; /* mode FF_PD, FF_ONLY or PD_ONLY as wanted with a valid
                                           calibration; forced to PD_ONLY without one */
  mbot_gyrodometry_params_t gyrodometry;
  float wheel_base_m;          /* track width, > 0 */
  float max_wheel_mps;         /* setpoint limit per wheel, > 0 */
  uint64_t command_timeout_us; /* > 0 */
} mbot_drive_config_t;

/* MBot Classic defaults: mbot_core's encoder, controller and gyrodometry defaults, left encoder
 * polarity +1 and right -1 (the right motor is mounted mirrored), 0.8 m/s wheel limit, 0.5 s
 * command timeout. */
mbot_drive_config_t mbot_drive_default_config(void);

typedef struct mbot_drive_inputs {
  int32_t left_ticks; /* free-running encoder counters, raw (polarity applied here) */
  int32_t right_ticks;
  float gyro_z_radps; /* counter-clockwise rate about the robot's z axis */
  bool gyro_valid;    /* false: the IMU did not answer this step */
  float dt_s;         /* time since the previous step, > 0 */
  uint64_t now_us;    /* monotonic clock, for the watchdog */
} mbot_drive_inputs_t;

typedef struct mbot_drive {
  mbot_drive_config_t config;
  mbot_wheel_mode_t wheel_mode; /* effective mode */
  mbot_encoder_t left_encoder;
  mbot_encoder_t right_encoder;
  mbot_wheel_controller_t left_controller;
  mbot_wheel_controller_t right_controller;
  mbot_watchdog_t watchdog;
  mbot_gyrodometry_params_t gyrodometry;
  mbot_pose2_t pose;
  mbot_drive_command_kind_t command;
  float command_a;
  float command_b;
  /* Results of the last step. */
  float left_speed_mps;
  float right_speed_mps;
  float left_setpoint_mps;
  float right_setpoint_mps;
  float left_duty;
  float right_duty;
  float v_mps; /* body velocity from the wheel speeds */
  float w_radps;
  bool timed_out;    /* the watchdog stopped the motors in this step */
  uint32_t timeouts; /* steps in which the watchdog stopped the motors, since init */
  mbot_heading_source_t heading_source;
} mbot_drive_t;

/* Validates the config (MBOT_ERR_BAD_PARAM) and starts stopped at pose (0, 0, 0). calib may be
 * NULL (no valid calibration: PD_ONLY); a non-NULL calib must pass mbot_calibration_is_valid. */
mbot_status_t mbot_drive_init(mbot_drive_t *drive, const mbot_drive_config_t *config, const mbot_calibration_t *calib);

/* Accepts a command at time now_us and feeds the watchdog. MBOT_DRIVE_CMD_NONE stops. */
mbot_status_t mbot_drive_command(mbot_drive_t *drive, mbot_drive_command_kind_t kind, float a, float b,
                                 uint64_t now_us);

/* Drops the current command: duty 0 from the next step until a new command. */
void mbot_drive_stop(mbot_drive_t *drive);

/* Replaces the pose (e.g. the host's odometry reset); refuses non-finite values. */
mbot_status_t mbot_drive_set_pose(mbot_drive_t *drive, mbot_pose2_t pose);

/* One loop iteration. On MBOT_ERR_BAD_DT the encoders keep their reference count, odometry is
 * not advanced, and the duties are set to 0 (a loop that cannot measure time must not drive). */
mbot_status_t mbot_drive_step(mbot_drive_t *drive, const mbot_drive_inputs_t *in);

#ifdef __cplusplus
}
#endif

#endif
