#include "mbot_core/wheel_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "mbot_core/encoder.h"
#include "mbot_core/params.h"

namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kDt = 0.01f;  // 100 Hz control loop

// First-order DC motor + wheel with a deadband, integrated exactly between control steps:
//   speed' = (gain * (duty - deadband * sign(duty)) - speed) / tau  for |duty| > deadband,
//   speed' = -speed / tau                                           inside the deadband.
struct Motor {
  float gain;      // m/s per unit duty
  float deadband;  // duty
  float tau_s;
  float speed_mps = 0.0f;
  double position_m = 0.0;

  void step(float duty, float dt_s) {
    const float a = std::fabs(duty);
    const float target = a > deadband ? gain * (duty - std::copysign(deadband, duty)) : 0.0f;
    const float decay = std::exp(-dt_s / tau_s);
    const float next = target + (speed_mps - target) * decay;
    // Exact position integral of the exponential approach over the step.
    position_m += static_cast<double>(target * dt_s + (speed_mps - target) * tau_s * (1.0f - decay));
    speed_mps = next;
  }
};

const mbot_wheel_calib_t kCalib = mbot_calibration_default().left;
const float kCalDeadband = -kCalib.forward.intercept_mps / kCalib.forward.slope;

// The real motor is 10% weaker than calibrated and its deadband 10% wider.
Motor weak_motor() { return Motor{0.9f * kCalib.forward.slope, 1.1f * kCalDeadband, 0.05f}; }

struct Trace {
  std::vector<float> speed;
  std::vector<float> duty;
  float at(float t_s) const { return speed[static_cast<size_t>(std::lround(t_s / kDt)) - 1]; }
  float mean_speed(float t0_s, float t1_s) const {
    const size_t i0 = static_cast<size_t>(std::lround(t0_s / kDt));
    const size_t i1 = static_cast<size_t>(std::lround(t1_s / kDt));
    double sum = 0.0;
    for (size_t i = i0; i < i1; ++i) sum += speed[i];
    return static_cast<float>(sum / static_cast<double>(i1 - i0));
  }
};

Trace run(const mbot_wheel_controller_params_t &p, Motor motor, float setpoint_mps, float duration_s) {
  mbot_wheel_controller_t c;
  EXPECT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
  Trace tr;
  const int steps = static_cast<int>(std::lround(duration_s / kDt));
  for (int k = 0; k < steps; ++k) {
    float duty = 0.0f;
    EXPECT_EQ(mbot_wheel_controller_update(&c, setpoint_mps, motor.speed_mps, kDt, &duty), MBOT_OK);
    motor.step(duty, kDt);
    tr.speed.push_back(motor.speed_mps);
    tr.duty.push_back(duty);
  }
  return tr;
}

float overshoot(const Trace &tr, float sp) {
  float peak = 0.0f;
  for (float v : tr.speed) peak = std::max(peak, v / sp);
  return peak - 1.0f;
}

// Steady-state speed the motor reaches under a constant duty.
float open_loop_speed(const Motor &m, float duty) { return m.gain * (duty - m.deadband); }

TEST(WheelController, FeedforwardAloneIsExactOnTheCalibratedMotor) {
  mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  p.mode = MBOT_WHEEL_MODE_FF_ONLY;
  const Motor exact{kCalib.forward.slope, kCalDeadband, 0.05f};
  const Trace tr = run(p, exact, 0.5f, 1.0f);
  EXPECT_NEAR(tr.mean_speed(0.8f, 1.0f), 0.5f, 0.5f * 0.005f);
}

TEST(WheelController, FeedforwardOnlyShowsTheModelMismatchAsSteadyStateError) {
  mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  p.mode = MBOT_WHEEL_MODE_FF_ONLY;
  const Motor m = weak_motor();
  const float sp = 0.5f;
  const Trace tr = run(p, m, sp, 2.0f);
  const float ss = tr.mean_speed(1.5f, 2.0f);
  EXPECT_GT((sp - ss) / sp, 0.05f);
  EXPECT_NEAR(ss, open_loop_speed(m, mbot_calib_feedforward(&kCalib, sp)), 1e-3f);
}

TEST(WheelController, ReportGainsCutTheFeedforwardErrorByTheLoopGain) {
  mbot_wheel_controller_params_t ff_only = mbot_wheel_controller_default_params();
  ff_only.mode = MBOT_WHEEL_MODE_FF_ONLY;
  const mbot_wheel_controller_params_t pd = mbot_wheel_controller_default_params();
  const Motor m = weak_motor();
  const float sp = 0.5f;
  const float ff_err = sp - run(ff_only, m, sp, 3.0f).mean_speed(2.5f, 3.0f);
  const Trace tr = run(pd, m, sp, 3.0f);
  const float pd_err = sp - tr.mean_speed(2.5f, 3.0f);
  // A type-0 loop: error = feedforward error / (1 + g kp); no integral term by default.
  EXPECT_NEAR(pd_err, ff_err / (1.0f + m.gain * pd.kp), 0.15f * pd_err);
  EXPECT_LT(overshoot(tr, sp), 0.10f);
  const auto late = std::minmax_element(tr.speed.end() - 50, tr.speed.end());
  EXPECT_LT(*late.second - *late.first, 0.005f * sp);  // settled, not oscillating
}

TEST(WheelController, WithIntegralActionStepsSettleWithin2PercentIn0p5s) {
  mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  p.ki = 5.0f;
  p.kd = 0.02f;
  for (float sp : {0.2f, 0.5f, -0.3f}) {
    const Trace tr = run(p, weak_motor(), sp, 1.5f);
    EXPECT_LT(overshoot(tr, sp), 0.10f) << sp;
    for (size_t i = static_cast<size_t>(std::lround(0.5f / kDt)) - 1; i < tr.speed.size(); ++i) {
      ASSERT_LT(std::fabs(tr.speed[i] - sp), 0.02f * std::fabs(sp))
          << "sp " << sp << " t " << static_cast<float>(i + 1) * kDt;
    }
  }
}

TEST(WheelController, SaturationHoldsForHugeSetpoints) {
  const mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  for (float sp : {1e6f, 1e30f, std::numeric_limits<float>::max(), -std::numeric_limits<float>::max()}) {
    mbot_wheel_controller_t c;
    ASSERT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
    Motor m = weak_motor();
    for (int k = 0; k < 200; ++k) {
      float duty = 0.0f;
      ASSERT_EQ(mbot_wheel_controller_update(&c, sp, m.speed_mps, kDt, &duty), MBOT_OK);
      ASSERT_LE(std::fabs(duty), p.duty_limit);
      if (k > 0) {
        ASSERT_EQ(duty, std::copysign(p.duty_limit, sp)) << k;
      }
      m.step(duty, kDt);
    }
    EXPECT_TRUE(std::isfinite(c.setpoint_filter.y));
    EXPECT_TRUE(std::isfinite(c.derivative_filter.y));
  }
}

TEST(WheelController, HugeMeasurementStillGivesABoundedOutput) {
  const mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  mbot_wheel_controller_t c;
  ASSERT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
  float duty = 0.0f;
  ASSERT_EQ(mbot_wheel_controller_update(&c, 0.3f, 1e30f, kDt, &duty), MBOT_OK);
  EXPECT_EQ(duty, -p.duty_limit);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(mbot_wheel_controller_update(&c, 0.3f, 0.3f, kDt, &duty), MBOT_OK);
    ASSERT_LE(std::fabs(duty), p.duty_limit);
  }
}

TEST(WheelController, RejectsNonFiniteInputAndBadDtKeepingState) {
  const mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  mbot_wheel_controller_t c;
  ASSERT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
  float duty = 0.0f;
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(mbot_wheel_controller_update(&c, 0.4f, 0.1f, kDt, &duty), MBOT_OK);
  }
  mbot_wheel_controller_t before;
  std::memcpy(&before, &c, sizeof c);
  const float last = duty;
  struct Case {
    float sp, meas, dt;
    mbot_status_t want;
  };
  const Case cases[] = {{kNan, 0.1f, kDt, MBOT_ERR_NONFINITE}, {0.4f, kNan, kDt, MBOT_ERR_NONFINITE},
                        {kInf, 0.1f, kDt, MBOT_ERR_NONFINITE}, {0.4f, -kInf, kDt, MBOT_ERR_NONFINITE},
                        {0.4f, 0.1f, 0.0f, MBOT_ERR_BAD_DT},   {0.4f, 0.1f, -kDt, MBOT_ERR_BAD_DT},
                        {0.4f, 0.1f, kNan, MBOT_ERR_BAD_DT},   {0.4f, 0.1f, kInf, MBOT_ERR_BAD_DT}};
  for (const Case &cs : cases) {
    duty = 123.0f;
    EXPECT_EQ(mbot_wheel_controller_update(&c, cs.sp, cs.meas, cs.dt, &duty), cs.want);
    EXPECT_EQ(duty, last);
    EXPECT_EQ(std::memcmp(&before, &c, sizeof c), 0);
  }
  // A dt so small that the error derivative overflows float is survived, not propagated.
  ASSERT_EQ(mbot_wheel_controller_update(&c, 0.4f, 0.1f, 1e-44f, &duty), MBOT_OK);
  EXPECT_TRUE(std::isfinite(duty));
  EXPECT_TRUE(std::isfinite(c.derivative_filter.y));
  EXPECT_EQ(mbot_wheel_controller_update(nullptr, 0.4f, 0.1f, kDt, &duty), MBOT_ERR_NULL);
}

TEST(WheelController, ZeroSetpointEndsInZeroFeedforwardAndNegligibleDuty) {
  const mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  mbot_wheel_controller_t c;
  ASSERT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
  Motor m = weak_motor();
  float duty = 0.0f;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(mbot_wheel_controller_update(&c, 0.5f, m.speed_mps, kDt, &duty), MBOT_OK);
    m.step(duty, kDt);
  }
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(mbot_wheel_controller_update(&c, 0.0f, m.speed_mps, kDt, &duty), MBOT_OK);
    m.step(duty, kDt);
  }
  EXPECT_EQ(c.setpoint_filter.y, 0.0f);
  EXPECT_EQ(c.ff_duty, 0.0f);
  EXPECT_LT(std::fabs(duty), 1e-3f);
  EXPECT_LT(std::fabs(m.speed_mps), 1e-3f);

  mbot_wheel_controller_t at_rest;
  ASSERT_EQ(mbot_wheel_controller_init(&at_rest, &p, &kCalib), MBOT_OK);
  ASSERT_EQ(mbot_wheel_controller_update(&at_rest, 0.0f, 0.0f, kDt, &duty), MBOT_OK);
  EXPECT_EQ(duty, 0.0f);
}

TEST(WheelController, FeedbackOnlyNeedsNoCalibrationAndPushesTheRightWay) {
  mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  mbot_wheel_controller_t c;
  EXPECT_EQ(mbot_wheel_controller_init(&c, &p, nullptr), MBOT_ERR_NULL);
  p.mode = MBOT_WHEEL_MODE_PD_ONLY;
  ASSERT_EQ(mbot_wheel_controller_init(&c, &p, nullptr), MBOT_OK);
  const Trace tr = run(p, weak_motor(), 0.4f, 2.0f);
  const float ss = tr.mean_speed(1.5f, 2.0f);
  EXPECT_GT(ss, 0.0f);
  EXPECT_LT(ss, 0.4f);
  for (float d : tr.duty) ASSERT_LE(std::fabs(d), p.duty_limit);
}

TEST(WheelController, InitRefusesBadParamsAndCalibration) {
  mbot_wheel_controller_t c;
  const mbot_wheel_controller_params_t good = mbot_wheel_controller_default_params();
  EXPECT_EQ(mbot_wheel_controller_params_check(&good), MBOT_OK);
  auto refused = [&](void (*mutate)(mbot_wheel_controller_params_t &)) {
    mbot_wheel_controller_params_t p = good;
    mutate(p);
    return mbot_wheel_controller_init(&c, &p, &kCalib) == MBOT_ERR_BAD_PARAM;
  };
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.kp = kNan; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.kd = -0.1f; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.ki = kInf; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.duty_limit = 1.5f; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.duty_limit = 0.0f; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.setpoint_cutoff_hz = 0.0f; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.speed_input_limit_mps = -1.0f; }));
  EXPECT_TRUE(refused([](mbot_wheel_controller_params_t &p) { p.mode = static_cast<mbot_wheel_mode_t>(7); }));
  mbot_wheel_calib_t bad = kCalib;
  bad.forward.slope = -1.0f;
  EXPECT_EQ(mbot_wheel_controller_init(&c, &good, &bad), MBOT_ERR_BAD_PARAM);
}

TEST(WheelController, TracksThroughAQuantisedEncoder) {
  mbot_wheel_controller_params_t p = mbot_wheel_controller_default_params();
  p.ki = 5.0f;
  p.kd = 0.02f;
  mbot_wheel_controller_t c;
  ASSERT_EQ(mbot_wheel_controller_init(&c, &p, &kCalib), MBOT_OK);
  const mbot_encoder_params_t ep = mbot_encoder_default_params();
  mbot_encoder_t enc;
  ASSERT_EQ(mbot_encoder_init(&enc, &ep), MBOT_OK);
  const double m_per_tick = 2.0 * 3.14159265358979 * ep.wheel_radius_m / ep.ticks_per_rev;
  Motor m = weak_motor();
  const float sp = 0.3f;
  double sum = 0.0;
  int n = 0;
  float measured = 0.0f;
  ASSERT_EQ(mbot_encoder_update(&enc, 0, kDt, nullptr, nullptr), MBOT_OK);
  for (int k = 0; k < 200; ++k) {
    float duty = 0.0f;
    ASSERT_EQ(mbot_wheel_controller_update(&c, sp, measured, kDt, &duty), MBOT_OK);
    ASSERT_LE(std::fabs(duty), p.duty_limit);
    m.step(duty, kDt);
    const auto ticks = static_cast<int32_t>(std::floor(m.position_m / m_per_tick));
    ASSERT_EQ(mbot_encoder_update(&enc, ticks, kDt, nullptr, &measured), MBOT_OK);
    if (k >= 100) {
      sum += m.speed_mps;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, sp, 0.02 * sp);
}

}  // namespace
