// The drive loop (stop at start-up and on timeout, PD-only without calibration, limits) and the
// calibration sweep (fits a simulated wheel, fails on a wheel wired backwards).
#include <gtest/gtest.h>

#include <cmath>

#include "mbot_app/calib_sweep.h"
#include "mbot_app/drive.h"
#include "wheel_model.hpp"

namespace {

constexpr float kDt = 0.01f;
constexpr uint64_t kDtUs = 10000u;

struct Rig {
  mbot_drive_config_t config = mbot_drive_default_config();
  mbot_drive_t drive{};
  WheelModel left, right;
  uint64_t now_us = 0;

  explicit Rig(const mbot_calibration_t* calib) {
    left.enc = config.left_encoder;
    right.enc = config.right_encoder;
    EXPECT_EQ(mbot_drive_init(&drive, &config, calib), MBOT_OK);
  }
  void step() {
    now_us += kDtUs;
    left.step(drive.left_duty, kDt);
    right.step(drive.right_duty, kDt);
    const mbot_drive_inputs_t in = {left.raw_ticks(), right.raw_ticks(), 0.0f, false, kDt, now_us};
    ASSERT_EQ(mbot_drive_step(&drive, &in), MBOT_OK);
  }
};

TEST(Drive, MotorsStayStoppedUntilTheFirstCommand) {
  const mbot_calibration_t c = mbot_calibration_default();
  Rig rig(&c);
  for (int i = 0; i < 100; ++i) {
    rig.step();
    EXPECT_EQ(rig.drive.left_duty, 0.0f);
    EXPECT_EQ(rig.drive.right_duty, 0.0f);
  }
  EXPECT_EQ(rig.drive.timeouts, 0u);  // never commanded: nothing to time out
}

TEST(Drive, FollowsAVelocityCommandAndStopsHalfASecondAfterTheLastOne) {
  const mbot_calibration_t c = mbot_calibration_default();
  Rig rig(&c);
  for (int i = 0; i < 150; ++i) {  // 1.5 s of commands at 100 Hz
    ASSERT_EQ(mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_BODY_VEL, 0.3f, 0.0f, rig.now_us), MBOT_OK);
    rig.step();
  }
  EXPECT_NEAR(rig.drive.v_mps, 0.3f, 0.1f);
  EXPECT_GT(rig.drive.pose.x_m, 0.2f);
  const uint64_t last_command_us = rig.now_us - kDtUs;
  while (rig.now_us < last_command_us + 490000u) {
    rig.step();
    EXPECT_NE(rig.drive.left_duty, 0.0f);
  }
  while (rig.now_us < last_command_us + 510000u) rig.step();
  EXPECT_EQ(rig.drive.left_duty, 0.0f);
  EXPECT_EQ(rig.drive.right_duty, 0.0f);
  EXPECT_EQ(rig.drive.timeouts, 1u);
}

TEST(Drive, WithoutCalibrationItDrivesFeedbackOnly) {
  Rig rig(nullptr);
  EXPECT_EQ(rig.drive.wheel_mode, MBOT_WHEEL_MODE_PD_ONLY);
  for (int i = 0; i < 100; ++i) {
    mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_WHEEL_VEL, 0.3f, 0.3f, rig.now_us);
    rig.step();
    EXPECT_EQ(rig.drive.left_controller.ff_duty, 0.0f);
  }
  EXPECT_GT(rig.drive.left_speed_mps, 0.0f);
  EXPECT_GT(rig.drive.right_speed_mps, 0.0f);
}

TEST(Drive, RefusesBadCommandsAndBadCalibration) {
  const mbot_calibration_t c = mbot_calibration_default();
  Rig rig(&c);
  EXPECT_EQ(mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_BODY_VEL, NAN, 0.0f, 0u), MBOT_ERR_NONFINITE);
  EXPECT_EQ(rig.drive.command, MBOT_DRIVE_CMD_NONE);
  EXPECT_FALSE(rig.drive.watchdog.has_command);
  mbot_calibration_t bad = c;
  bad.left.forward.slope = -1.0f;
  mbot_drive_t d;
  EXPECT_EQ(mbot_drive_init(&d, &rig.config, &bad), MBOT_ERR_BAD_PARAM);
}

TEST(Drive, DutyCommandsAreClampedAndVelocityIsLimitedKeepingCurvature) {
  const mbot_calibration_t c = mbot_calibration_default();
  Rig rig(&c);
  mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_WHEEL_DUTY, 3.0f, -2.0f, rig.now_us);
  rig.step();
  EXPECT_EQ(rig.drive.left_duty, 1.0f);
  EXPECT_EQ(rig.drive.right_duty, -1.0f);
  mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_WHEEL_VEL, 2.0f, 1.0f, rig.now_us);
  rig.step();
  EXPECT_FLOAT_EQ(rig.drive.left_setpoint_mps, rig.config.max_wheel_mps);
  EXPECT_FLOAT_EQ(rig.drive.right_setpoint_mps, rig.config.max_wheel_mps / 2.0f);
}

TEST(Drive, ABadTimeStepStopsTheMotors) {
  const mbot_calibration_t c = mbot_calibration_default();
  Rig rig(&c);
  mbot_drive_command(&rig.drive, MBOT_DRIVE_CMD_WHEEL_DUTY, 0.5f, 0.5f, rig.now_us);
  rig.step();
  const mbot_drive_inputs_t in = {0, 0, 0.0f, false, 0.0f, rig.now_us};
  EXPECT_EQ(mbot_drive_step(&rig.drive, &in), MBOT_ERR_BAD_DT);
  EXPECT_EQ(rig.drive.left_duty, 0.0f);
}

// Runs a whole sweep against two simulated wheels and returns the final state.
mbot_calib_sweep_state_t run_sweep(mbot_calib_sweep_t* sweep, WheelModel& left, WheelModel& right,
                                   const mbot_drive_config_t& config) {
  const mbot_calib_sweep_params_t p = mbot_calib_sweep_default_params();
  const mbot_calib_fit_params_t fit = mbot_calib_fit_default_params();
  EXPECT_EQ(mbot_calib_sweep_start(sweep, &p, &fit, &config.left_encoder, &config.right_encoder), MBOT_OK);
  float duty = 0.0f;
  mbot_calib_sweep_state_t st = MBOT_CALIB_SWEEP_RUNNING;
  for (int i = 0; i < 5000 && st == MBOT_CALIB_SWEEP_RUNNING; ++i) {
    left.step(duty, kDt);
    right.step(duty, kDt);
    st = mbot_calib_sweep_step(sweep, left.raw_ticks(), right.raw_ticks(), kDt, &duty);
  }
  EXPECT_EQ(duty, 0.0f);
  return st;
}

TEST(CalibSweep, RecoversTheWheelsOwnLineAndDeadband) {
  const mbot_drive_config_t config = mbot_drive_default_config();
  WheelModel left, right;
  left.enc = config.left_encoder;
  right.enc = config.right_encoder;
  right.slope = 0.8f;
  right.deadband_duty = 0.1f;
  mbot_calib_sweep_t sweep;
  mbot_calib_sweep_init(&sweep);
  ASSERT_EQ(run_sweep(&sweep, left, right, config), MBOT_CALIB_SWEEP_DONE);
  EXPECT_EQ(sweep.n_done, 32u);
  const mbot_calibration_t& r = sweep.result;
  EXPECT_NEAR(r.left.forward.slope, 0.95f, 0.05f);
  EXPECT_NEAR(mbot_affine_fit_zero_speed_duty(&r.left.forward), 0.07f, 0.02f);
  EXPECT_NEAR(r.right.forward.slope, 0.8f, 0.05f);
  EXPECT_NEAR(mbot_affine_fit_zero_speed_duty(&r.right.forward), 0.10f, 0.02f);
  EXPECT_NEAR(mbot_affine_fit_zero_speed_duty(&r.right.backward), -0.10f, 0.02f);
  EXPECT_TRUE(mbot_calibration_is_valid(&r));
}

TEST(CalibSweep, AWheelWiredBackwardsFailsTheCalibration) {
  const mbot_drive_config_t config = mbot_drive_default_config();
  WheelModel left, right;
  left.enc = config.left_encoder;
  right.enc = config.right_encoder;
  left.enc.polarity = -config.left_encoder.polarity;  // the encoder counts the other way
  mbot_calib_sweep_t sweep;
  mbot_calib_sweep_init(&sweep);
  EXPECT_EQ(run_sweep(&sweep, left, right, config), MBOT_CALIB_SWEEP_FAILED);
  EXPECT_NE(sweep.left_status, MBOT_OK);
  EXPECT_EQ(sweep.right_status, MBOT_OK);
}

TEST(CalibSweep, AlternatesDirectionAndRefusesBadParams) {
  EXPECT_FLOAT_EQ(mbot_calib_sweep_duty_at(0.05f, 0), 0.05f);
  EXPECT_FLOAT_EQ(mbot_calib_sweep_duty_at(0.05f, 1), -0.05f);
  EXPECT_FLOAT_EQ(mbot_calib_sweep_duty_at(0.05f, 6), 0.2f);
  mbot_calib_sweep_t sweep;
  mbot_calib_sweep_init(&sweep);
  mbot_calib_sweep_params_t p = mbot_calib_sweep_default_params();
  p.duty_step = 0.01f;  // 160 samples: more than the buffer
  const mbot_calib_fit_params_t fit = mbot_calib_fit_default_params();
  const mbot_encoder_params_t enc = mbot_encoder_default_params();
  EXPECT_EQ(mbot_calib_sweep_start(&sweep, &p, &fit, &enc, &enc), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(sweep.state, MBOT_CALIB_SWEEP_IDLE);
}

}  // namespace
