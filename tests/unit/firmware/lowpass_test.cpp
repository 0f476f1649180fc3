#include "mbot_core/lowpass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(Lowpass, AlphaIsTheRcDiscretisation) {
  const float fc = 10.0f;
  const float dt = 0.01f;
  const float rc = 1.0f / (2.0f * 3.14159265f * fc);
  EXPECT_NEAR(mbot_lowpass_alpha(fc, dt), dt / (dt + rc), 1e-6f);
}

TEST(Lowpass, AlphaIsInUnitIntervalAndGrowsWithDt) {
  float prev = 0.0f;
  for (float dt = 1e-4f; dt < 10.0f; dt *= 2.0f) {
    const float a = mbot_lowpass_alpha(10.0f, dt);
    EXPECT_GT(a, prev);
    EXPECT_LT(a, 1.0f);
    prev = a;
  }
}

TEST(Lowpass, AlphaIsZeroForInvalidInput) {
  EXPECT_EQ(mbot_lowpass_alpha(10.0f, 0.0f), 0.0f);
  EXPECT_EQ(mbot_lowpass_alpha(10.0f, -0.01f), 0.0f);
  EXPECT_EQ(mbot_lowpass_alpha(10.0f, kNan), 0.0f);
  EXPECT_EQ(mbot_lowpass_alpha(0.0f, 0.01f), 0.0f);
  EXPECT_EQ(mbot_lowpass_alpha(kInf, 0.01f), 0.0f);
}

TEST(Lowpass, StepResponseIsMonotoneAndReachesOneTimeConstantMark) {
  mbot_lowpass_t f;
  ASSERT_EQ(mbot_lowpass_init(&f, 10.0f, 0.0f), MBOT_OK);
  const float dt = 1e-4f;
  const float tau = 1.0f / (2.0f * 3.14159265f * 10.0f);
  float prev = 0.0f;
  const int steps = static_cast<int>(std::lround(tau / dt));
  for (int i = 0; i < steps; ++i) {
    ASSERT_EQ(mbot_lowpass_update(&f, 1.0f, dt), MBOT_OK);
    ASSERT_GE(f.y, prev);
    ASSERT_LE(f.y, 1.0f);
    prev = f.y;
  }
  EXPECT_NEAR(f.y, 1.0f - std::exp(-1.0f), 0.01f);
  for (int i = 0; i < 20 * steps; ++i) ASSERT_EQ(mbot_lowpass_update(&f, 1.0f, dt), MBOT_OK);
  EXPECT_NEAR(f.y, 1.0f, 1e-4f);
}

TEST(Lowpass, ResultBarelyDependsOnStepSize) {
  mbot_lowpass_t fine;
  mbot_lowpass_t coarse;
  ASSERT_EQ(mbot_lowpass_init(&fine, 10.0f, 0.0f), MBOT_OK);
  ASSERT_EQ(mbot_lowpass_init(&coarse, 10.0f, 0.0f), MBOT_OK);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(mbot_lowpass_update(&fine, 1.0f, 1e-4f), MBOT_OK);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(mbot_lowpass_update(&coarse, 1.0f, 1e-3f), MBOT_OK);
  EXPECT_NEAR(fine.y, coarse.y, 0.01f);
}

TEST(Lowpass, RejectsNonFiniteInputAndBadDtKeepingState) {
  mbot_lowpass_t f;
  ASSERT_EQ(mbot_lowpass_init(&f, 10.0f, 0.25f), MBOT_OK);
  EXPECT_EQ(mbot_lowpass_update(&f, kNan, 0.01f), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_lowpass_update(&f, kInf, 0.01f), MBOT_ERR_NONFINITE);
  EXPECT_EQ(mbot_lowpass_update(&f, 1.0f, 0.0f), MBOT_ERR_BAD_DT);
  EXPECT_EQ(mbot_lowpass_update(&f, 1.0f, -1.0f), MBOT_ERR_BAD_DT);
  EXPECT_EQ(mbot_lowpass_update(&f, 1.0f, kNan), MBOT_ERR_BAD_DT);
  EXPECT_EQ(f.y, 0.25f);
  EXPECT_EQ(mbot_lowpass_reset(&f, kNan), MBOT_ERR_NONFINITE);
  EXPECT_EQ(f.y, 0.25f);
  EXPECT_EQ(mbot_lowpass_update(nullptr, 1.0f, 0.01f), MBOT_ERR_NULL);
}

TEST(Lowpass, OverflowKeepsPreviousOutput) {
  mbot_lowpass_t f;
  ASSERT_EQ(mbot_lowpass_init(&f, 10.0f, -std::numeric_limits<float>::max()), MBOT_OK);
  EXPECT_EQ(mbot_lowpass_update(&f, std::numeric_limits<float>::max(), 0.01f), MBOT_ERR_NONFINITE);
  EXPECT_TRUE(std::isfinite(f.y));
}

TEST(Lowpass, InitRejectsBadCutoff) {
  mbot_lowpass_t f;
  EXPECT_EQ(mbot_lowpass_init(&f, 0.0f, 0.0f), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_lowpass_init(&f, -1.0f, 0.0f), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_lowpass_init(&f, kNan, 0.0f), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_lowpass_init(&f, 10.0f, kNan), MBOT_ERR_NONFINITE);
}

TEST(Status, EveryCodeHasAName) {
  for (int s = MBOT_OK; s <= MBOT_ERR_DEGENERATE; ++s) {
    const char *name = mbot_status_str(static_cast<mbot_status_t>(s));
    ASSERT_NE(name, nullptr);
    EXPECT_STRNE(name, "unknown status");
  }
}

}  // namespace
