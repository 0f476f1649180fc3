#include "mbot_core/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "mbot_core/params.h"

namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// A motor with a deadband, a stiction-shaped start and flattening near full duty; linear
// (the fitted region) for 0.1 <= |duty| <= 0.9.
struct SyntheticMotor {
  mbot_affine_fit_t forward{0.95f, -0.06f};
  mbot_affine_fit_t backward{1.02f, 0.08f};

  float line(float duty) const {
    const mbot_affine_fit_t &f = duty >= 0.0f ? forward : backward;
    return f.slope * duty + f.intercept_mps;
  }
  float speed(float duty) const {
    const float s = duty >= 0.0f ? 1.0f : -1.0f;
    const float a = std::fabs(duty);
    const mbot_affine_fit_t &f = duty >= 0.0f ? forward : backward;
    const float edge = s * (-f.intercept_mps / f.slope);  // |zero-speed duty|
    if (a <= edge) return 0.0f;
    if (a < 0.1f) {  // below the line: quadratic take-off from the deadband edge
      const float u = (a - edge) / (0.1f - edge);
      return u * u * line(s * 0.1f);
    }
    if (a > 0.9f) return line(s * 0.9f) + 0.3f * (line(duty) - line(s * 0.9f));
    return line(duty);
  }
};

struct Sweep {
  std::vector<float> duty;
  std::vector<float> speed;
};

Sweep make_sweep(const SyntheticMotor &m, unsigned seed, float noise_mps) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, noise_mps);
  Sweep s;
  for (int i = -200; i <= 200; ++i) {
    const float d = static_cast<float>(i) * 0.005f;
    s.duty.push_back(d);
    const float v = m.speed(d);
    s.speed.push_back(v == 0.0f ? 0.0f : v + noise(rng));  // a stalled wheel reads exactly 0
  }
  return s;
}

float rel_err(float got, float want) { return std::fabs(got - want) / std::fabs(want); }

TEST(Calibration, DefaultsAreTheReportFitsMirroredAndValid) {
  const mbot_calibration_t c = mbot_calibration_default();
  EXPECT_FLOAT_EQ(c.left.forward.slope, 0.9977f);
  EXPECT_FLOAT_EQ(c.left.forward.intercept_mps, -0.07f);
  EXPECT_FLOAT_EQ(c.right.forward.slope, 0.97f);
  EXPECT_FLOAT_EQ(c.right.forward.intercept_mps, -0.0633f);
  EXPECT_FLOAT_EQ(c.left.backward.slope, c.left.forward.slope);
  EXPECT_FLOAT_EQ(c.left.backward.intercept_mps, -c.left.forward.intercept_mps);
  EXPECT_TRUE(mbot_calibration_is_valid(&c));
  // The report's deadband: zero speed near duty 0.07.
  EXPECT_NEAR(mbot_affine_fit_zero_speed_duty(&c.left.forward), 0.07f, 0.005f);
  EXPECT_NEAR(mbot_affine_fit_zero_speed_duty(&c.left.backward), -0.07f, 0.005f);
}

TEST(Calibration, FitRecoversSlopeAndInterceptWithin2PercentAcrossSeeds) {
  const SyntheticMotor m;
  const mbot_calib_fit_params_t p = mbot_calib_fit_default_params();
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Sweep s = make_sweep(m, seed, 0.002f);
    mbot_wheel_calib_t c;
    ASSERT_EQ(mbot_calib_fit_wheel(s.duty.data(), s.speed.data(), s.duty.size(), &p, &c), MBOT_OK);
    EXPECT_LT(rel_err(c.forward.slope, m.forward.slope), 0.02f) << "seed " << seed;
    EXPECT_LT(rel_err(c.forward.intercept_mps, m.forward.intercept_mps), 0.02f) << seed;
    EXPECT_LT(rel_err(c.backward.slope, m.backward.slope), 0.02f) << "seed " << seed;
    EXPECT_LT(rel_err(c.backward.intercept_mps, m.backward.intercept_mps), 0.02f) << seed;
    EXPECT_TRUE(mbot_wheel_calib_is_valid(&c));
  }
}

TEST(Calibration, FitUsesExactlyTheSamplesTheRuleKeeps) {
  const SyntheticMotor m;
  const Sweep s = make_sweep(m, 7, 0.002f);
  const mbot_calib_fit_params_t p = mbot_calib_fit_default_params();
  float top = 0.0f;
  for (float d : s.duty) top = std::fmax(top, d);
  size_t expected = 0;
  for (size_t i = 0; i < s.duty.size(); ++i) {
    const float d = s.duty[i];
    if (d >= p.min_abs_duty && d <= p.top_fraction * top && s.speed[i] >= p.min_abs_speed_mps) ++expected;
  }
  mbot_affine_fit_t fit;
  size_t used = 0;
  ASSERT_EQ(mbot_calib_fit_direction(s.duty.data(), s.speed.data(), s.duty.size(), MBOT_DIR_FORWARD, &p, &fit, &used),
            MBOT_OK);
  EXPECT_EQ(used, expected);
  EXPECT_GT(used, 100u);
}

TEST(Calibration, WithoutExclusionTheEndsBiasTheFit) {
  const SyntheticMotor m;
  const Sweep s = make_sweep(m, 3, 0.002f);
  mbot_calib_fit_params_t all = mbot_calib_fit_default_params();
  all.min_abs_duty = 0.0f;
  all.min_abs_speed_mps = 0.0f;
  all.top_fraction = 1.0f;
  mbot_affine_fit_t fit;
  ASSERT_EQ(
      mbot_calib_fit_direction(s.duty.data(), s.speed.data(), s.duty.size(), MBOT_DIR_FORWARD, &all, &fit, nullptr),
      MBOT_OK);
  EXPECT_GT(rel_err(fit.slope, m.forward.slope), 0.02f);
}

TEST(Calibration, FitRefusesBadInput) {
  const mbot_calib_fit_params_t p = mbot_calib_fit_default_params();
  mbot_affine_fit_t fit{1.5f, -0.1f};
  size_t used = 99;
  const float d2[] = {0.3f, 0.5f, 1.0f};  // 1.0 is above the top fraction: 2 kept, 3 needed
  const float v2[] = {0.2f, 0.4f, 0.9f};
  EXPECT_EQ(mbot_calib_fit_direction(d2, v2, 3, MBOT_DIR_FORWARD, &p, &fit, &used), MBOT_ERR_TOO_FEW_SAMPLES);
  EXPECT_EQ(used, 2u);
  const float dn[] = {0.3f, 0.5f, kNan, 0.7f};
  const float vn[] = {0.2f, 0.4f, 0.5f, 0.6f};
  EXPECT_EQ(mbot_calib_fit_direction(dn, vn, 4, MBOT_DIR_FORWARD, &p, &fit, &used), MBOT_ERR_NONFINITE);
  const float dsame[] = {0.5f, 0.5f, 0.5f, 0.5f, 1.0f};
  const float vsame[] = {0.4f, 0.41f, 0.39f, 0.4f, 0.9f};  // the 1.0 is above the top fraction
  EXPECT_EQ(mbot_calib_fit_direction(dsame, vsame, 5, MBOT_DIR_FORWARD, &p, &fit, &used), MBOT_ERR_DEGENERATE);
  mbot_calib_fit_params_t bad = p;
  bad.top_fraction = 0.0f;
  EXPECT_EQ(mbot_calib_fit_direction(dn, vn, 4, MBOT_DIR_FORWARD, &bad, &fit, &used), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_calib_fit_direction(nullptr, vn, 4, MBOT_DIR_FORWARD, &p, &fit, &used), MBOT_ERR_NULL);
  EXPECT_FLOAT_EQ(fit.slope, 1.5f);  // untouched by every refusal
  EXPECT_FLOAT_EQ(fit.intercept_mps, -0.1f);
}

TEST(Calibration, FitWheelWritesNothingUnlessBothDirectionsFit) {
  const float d[] = {0.3f, 0.5f, 0.7f};  // forward only
  const float v[] = {0.23f, 0.43f, 0.63f};
  const mbot_calib_fit_params_t p = mbot_calib_fit_default_params();
  mbot_wheel_calib_t c = mbot_calibration_default().left;
  const mbot_wheel_calib_t before = c;
  EXPECT_EQ(mbot_calib_fit_wheel(d, v, 3, &p, &c), MBOT_ERR_TOO_FEW_SAMPLES);
  EXPECT_EQ(std::memcmp(&c, &before, sizeof c), 0);
}

TEST(Calibration, FeedforwardInvertsTheFit) {
  const mbot_calibration_t cal = mbot_calibration_default();
  for (const mbot_wheel_calib_t *c : {&cal.left, &cal.right}) {
    for (float v = -0.9f; v <= 0.9f; v += 0.01f) {
      if (std::fabs(v) < 1e-4f) continue;
      const float duty = mbot_calib_feedforward(c, v);
      EXPECT_EQ(duty > 0.0f, v > 0.0f) << v;
      EXPECT_NEAR(mbot_calib_predict_speed(c, duty), v, 1e-5f) << v;
    }
    EXPECT_EQ(mbot_calib_feedforward(c, 0.0f), 0.0f);
    EXPECT_EQ(mbot_calib_feedforward(c, kNan), 0.0f);
    // The mirrored default is symmetric.
    EXPECT_FLOAT_EQ(mbot_calib_feedforward(c, -0.4f), -mbot_calib_feedforward(c, 0.4f));
    // speed = slope * duty + intercept, so a tiny speed asks for about the deadband duty.
    EXPECT_NEAR(mbot_calib_feedforward(c, 1e-6f), mbot_affine_fit_zero_speed_duty(&c->forward), 1e-5f);
  }
}

TEST(Calibration, PredictIsZeroInsideTheDeadband) {
  const mbot_calibration_t cal = mbot_calibration_default();
  EXPECT_EQ(mbot_calib_predict_speed(&cal.left, 0.05f), 0.0f);
  EXPECT_EQ(mbot_calib_predict_speed(&cal.left, -0.05f), 0.0f);
  EXPECT_EQ(mbot_calib_predict_speed(&cal.left, 0.0f), 0.0f);
  EXPECT_GT(mbot_calib_predict_speed(&cal.left, 0.2f), 0.0f);
  EXPECT_LT(mbot_calib_predict_speed(&cal.left, -0.2f), 0.0f);
}

TEST(Calibration, ValidityRefusesImplausibleFits) {
  const mbot_affine_fit_t good{0.9977f, -0.07f};
  EXPECT_TRUE(mbot_affine_fit_is_valid(&good, MBOT_DIR_FORWARD));
  EXPECT_FALSE(mbot_affine_fit_is_valid(&good, MBOT_DIR_BACKWARD));  // deadband on wrong side
  const mbot_affine_fit_t bad[] = {
      {kNan, -0.07f}, {1.0f, kNan}, {0.0f, 0.0f}, {-1.0f, 0.07f}, {MBOT_CALIB_SLOPE_MAX * 2.0f, -0.07f},
      {1.0f, -0.8f},  // zero speed at duty 0.8: beyond the deadband limit
      {1.0f, 0.1f},   // forward wheel would move at negative duty
  };
  for (const mbot_affine_fit_t &f : bad) {
    EXPECT_FALSE(mbot_affine_fit_is_valid(&f, MBOT_DIR_FORWARD));
  }
  const mbot_affine_fit_t no_deadband_noise{1.0f, 0.01f};  // within the tolerance
  EXPECT_TRUE(mbot_affine_fit_is_valid(&no_deadband_noise, MBOT_DIR_FORWARD));
  EXPECT_EQ(mbot_calib_feedforward(nullptr, 0.1f), 0.0f);
  mbot_calibration_t c = mbot_calibration_default();
  c.right.backward.slope = kNan;
  EXPECT_FALSE(mbot_calibration_is_valid(&c));
  EXPECT_FALSE(mbot_calibration_is_valid(nullptr));
}

TEST(Calibration, FeedforwardNeverReversesForAToleratedPositiveIntercept) {
  mbot_wheel_calib_t c = mbot_calibration_default().left;
  c.forward.intercept_mps = 0.01f;
  ASSERT_TRUE(mbot_wheel_calib_is_valid(&c));
  EXPECT_EQ(mbot_calib_feedforward(&c, 0.005f), 0.0f);
  EXPECT_GT(mbot_calib_feedforward(&c, 0.02f), 0.0f);
}

}  // namespace
