#include "mbot_app/drive.h"

#include <math.h>
#include <stddef.h>

#include "mbot_core/kinematics.h"
#include "mbot_core/params.h"

#define DRIVE_MAX_WHEEL_MPS 0.8f

mbot_drive_config_t mbot_drive_default_config(void) {
  mbot_drive_config_t c;
  c.left_encoder = mbot_encoder_default_params();
  c.right_encoder = mbot_encoder_default_params();
  c.right_encoder.polarity = -1;
  c.wheel = mbot_wheel_controller_default_params();
  c.gyrodometry = mbot_gyrodometry_default_params();
  c.wheel_base_m = MBOT_CLASSIC_WHEEL_BASE_M;
  c.max_wheel_mps = DRIVE_MAX_WHEEL_MPS;
  c.command_timeout_us = MBOT_COMMAND_TIMEOUT_US;
  return c;
}

static bool pos_finite(float v) { return isfinite(v) && v > 0.0f; }

static float clampf(float v, float lo, float hi) {
  if (v < lo) return lo;
  if (v > hi) return hi;
  return v;
}

mbot_status_t mbot_drive_init(mbot_drive_t *drive, const mbot_drive_config_t *config, const mbot_calibration_t *calib) {
  if (drive == NULL || config == NULL) return MBOT_ERR_NULL;
  if (!pos_finite(config->wheel_base_m) || !pos_finite(config->max_wheel_mps) || config->command_timeout_us == 0u ||
      !mbot_gyrodometry_params_valid(&config->gyrodometry)) {
    return MBOT_ERR_BAD_PARAM;
  }
  if (calib != NULL && !mbot_calibration_is_valid(calib)) return MBOT_ERR_BAD_PARAM;

  mbot_wheel_controller_params_t wheel = config->wheel;
  if (calib == NULL) wheel.mode = MBOT_WHEEL_MODE_PD_ONLY;
  const mbot_wheel_calib_t *left_calib = (calib != NULL) ? &calib->left : NULL;
  const mbot_wheel_calib_t *right_calib = (calib != NULL) ? &calib->right : NULL;

  mbot_drive_t d;
  mbot_status_t st = mbot_encoder_init(&d.left_encoder, &config->left_encoder);
  if (st == MBOT_OK) st = mbot_encoder_init(&d.right_encoder, &config->right_encoder);
  if (st == MBOT_OK) st = mbot_wheel_controller_init(&d.left_controller, &wheel, left_calib);
  if (st == MBOT_OK) st = mbot_wheel_controller_init(&d.right_controller, &wheel, right_calib);
  if (st == MBOT_OK) st = mbot_watchdog_init(&d.watchdog, config->command_timeout_us);
  if (st != MBOT_OK) return st;

  d.config = *config;
  d.wheel_mode = wheel.mode;
  d.gyrodometry = config->gyrodometry;
  d.pose.x_m = 0.0f;
  d.pose.y_m = 0.0f;
  d.pose.theta_rad = 0.0f;
  d.command = MBOT_DRIVE_CMD_NONE;
  d.command_a = 0.0f;
  d.command_b = 0.0f;
  d.left_speed_mps = 0.0f;
  d.right_speed_mps = 0.0f;
  d.left_setpoint_mps = 0.0f;
  d.right_setpoint_mps = 0.0f;
  d.left_duty = 0.0f;
  d.right_duty = 0.0f;
  d.v_mps = 0.0f;
  d.w_radps = 0.0f;
  d.timed_out = false;
  d.timeouts = 0u;
  d.heading_source = MBOT_HEADING_FROM_ODOMETRY;
  *drive = d;
  return MBOT_OK;
}

mbot_status_t mbot_drive_command(mbot_drive_t *drive, mbot_drive_command_kind_t kind, float a, float b,
                                 uint64_t now_us) {
  if (drive == NULL) return MBOT_ERR_NULL;
  if (!isfinite(a) || !isfinite(b)) return MBOT_ERR_NONFINITE;
  switch (kind) {
    case MBOT_DRIVE_CMD_NONE:
    case MBOT_DRIVE_CMD_BODY_VEL:
    case MBOT_DRIVE_CMD_WHEEL_VEL:
    case MBOT_DRIVE_CMD_WHEEL_DUTY: break;
    default: return MBOT_ERR_BAD_PARAM;
  }
  drive->command = kind;
  drive->command_a = a;
  drive->command_b = b;
  mbot_watchdog_on_command(&drive->watchdog, now_us);
  return MBOT_OK;
}

void mbot_drive_stop(mbot_drive_t *drive) {
  if (drive == NULL) return;
  drive->command = MBOT_DRIVE_CMD_NONE;
}

mbot_status_t mbot_drive_set_pose(mbot_drive_t *drive, mbot_pose2_t pose) {
  if (drive == NULL) return MBOT_ERR_NULL;
  if (!isfinite(pose.x_m) || !isfinite(pose.y_m) || !isfinite(pose.theta_rad)) {
    return MBOT_ERR_NONFINITE;
  }
  pose.theta_rad = mbot_wrap_angle(pose.theta_rad);
  drive->pose = pose;
  return MBOT_OK;
}

static void drive_outputs_stopped(mbot_drive_t *d) {
  mbot_wheel_controller_reset(&d->left_controller);
  mbot_wheel_controller_reset(&d->right_controller);
  d->left_setpoint_mps = 0.0f;
  d->right_setpoint_mps = 0.0f;
  d->left_duty = 0.0f;
  d->right_duty = 0.0f;
}

/* Closed-loop wheel speeds: limit, then one controller step per wheel. */
static mbot_status_t drive_wheel_speeds(mbot_drive_t *d, float left_mps, float right_mps, float dt_s) {
  mbot_status_t st = mbot_limit_wheel_speeds(&left_mps, &right_mps, d->config.max_wheel_mps, NULL);
  if (st != MBOT_OK) return st;
  float left_duty = 0.0f;
  float right_duty = 0.0f;
  st = mbot_wheel_controller_update(&d->left_controller, left_mps, d->left_speed_mps, dt_s, &left_duty);
  if (st == MBOT_OK) {
    st = mbot_wheel_controller_update(&d->right_controller, right_mps, d->right_speed_mps, dt_s, &right_duty);
  }
  if (st != MBOT_OK) return st;
  d->left_setpoint_mps = left_mps;
  d->right_setpoint_mps = right_mps;
  d->left_duty = left_duty;
  d->right_duty = right_duty;
  return MBOT_OK;
}

static mbot_status_t drive_apply_command(mbot_drive_t *d, float dt_s) {
  switch (d->command) {
    case MBOT_DRIVE_CMD_BODY_VEL: {
      float left_mps = 0.0f;
      float right_mps = 0.0f;
      const mbot_status_t st =
          mbot_body_to_wheels(d->command_a, d->command_b, d->config.wheel_base_m, &left_mps, &right_mps);
      if (st != MBOT_OK) return st;
      return drive_wheel_speeds(d, left_mps, right_mps, dt_s);
    }
    case MBOT_DRIVE_CMD_WHEEL_VEL: return drive_wheel_speeds(d, d->command_a, d->command_b, dt_s);
    case MBOT_DRIVE_CMD_WHEEL_DUTY:
      mbot_wheel_controller_reset(&d->left_controller);
      mbot_wheel_controller_reset(&d->right_controller);
      d->left_setpoint_mps = 0.0f;
      d->right_setpoint_mps = 0.0f;
      d->left_duty = clampf(d->command_a, -1.0f, 1.0f);
      d->right_duty = clampf(d->command_b, -1.0f, 1.0f);
      return MBOT_OK;
    case MBOT_DRIVE_CMD_NONE: break;
  }
  drive_outputs_stopped(d);
  return MBOT_OK;
}

mbot_status_t mbot_drive_step(mbot_drive_t *drive, const mbot_drive_inputs_t *in) {
  if (drive == NULL || in == NULL) return MBOT_ERR_NULL;
  mbot_drive_t *d = drive;
  if (!pos_finite(in->dt_s)) {
    drive_outputs_stopped(d);
    return MBOT_ERR_BAD_DT;
  }

  float dsl_m = 0.0f;
  float dsr_m = 0.0f;
  (void)mbot_encoder_update(&d->left_encoder, in->left_ticks, in->dt_s, &dsl_m, &d->left_speed_mps);
  (void)mbot_encoder_update(&d->right_encoder, in->right_ticks, in->dt_s, &dsr_m, &d->right_speed_mps);
  (void)mbot_wheels_to_body(d->left_speed_mps, d->right_speed_mps, d->config.wheel_base_m, &d->v_mps, &d->w_radps);

  mbot_status_t pose_st;
  if (in->gyro_valid && isfinite(in->gyro_z_radps)) {
    pose_st = mbot_gyrodometry_update(&d->gyrodometry, &d->pose, dsl_m, dsr_m, in->gyro_z_radps * in->dt_s,
                                      d->config.wheel_base_m, &d->heading_source);
  } else {
    d->heading_source = MBOT_HEADING_FROM_ODOMETRY;
    pose_st = mbot_odometry_update(&d->pose, dsl_m, dsr_m, d->config.wheel_base_m);
  }

  d->timed_out = false;
  if (d->command != MBOT_DRIVE_CMD_NONE && mbot_watchdog_should_stop(&d->watchdog, in->now_us)) {
    d->command = MBOT_DRIVE_CMD_NONE;
    d->timed_out = true;
    d->timeouts += 1u;
  }
  const mbot_status_t cmd_st = drive_apply_command(d, in->dt_s);
  if (cmd_st != MBOT_OK) {
    drive_outputs_stopped(d);
    return cmd_st;
  }
  return pose_st;
}
