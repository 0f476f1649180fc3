#include "mbot_core/encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "mbot_core/params.h"

namespace {

constexpr float kPi = 3.14159265358979f;

TEST(Encoder, DefaultsAreMbotClassic) {
  const mbot_encoder_params_t p = mbot_encoder_default_params();
  EXPECT_EQ(p.ticks_per_rev, 78 * 20);
  EXPECT_FLOAT_EQ(p.wheel_radius_m, 0.04183f);
  EXPECT_EQ(p.polarity, 1);
  EXPECT_TRUE(mbot_encoder_params_valid(&p));
}

TEST(Encoder, OneRevolutionIsOneCircumference) {
  mbot_encoder_params_t p = mbot_encoder_default_params();
  EXPECT_NEAR(mbot_encoder_ticks_to_m(&p, p.ticks_per_rev), 2.0f * kPi * p.wheel_radius_m, 1e-6f);
  EXPECT_NEAR(mbot_encoder_ticks_to_m(&p, -p.ticks_per_rev), -2.0f * kPi * p.wheel_radius_m, 1e-6f);
  p.polarity = -1;
  EXPECT_NEAR(mbot_encoder_ticks_to_m(&p, p.ticks_per_rev), -2.0f * kPi * p.wheel_radius_m, 1e-6f);
}

TEST(Encoder, TickDeltaIsModular) {
  constexpr int32_t kMax = std::numeric_limits<int32_t>::max();
  constexpr int32_t kMin = std::numeric_limits<int32_t>::min();
  EXPECT_EQ(mbot_encoder_tick_delta(100, 130), 30);
  EXPECT_EQ(mbot_encoder_tick_delta(130, 100), -30);
  EXPECT_EQ(mbot_encoder_tick_delta(kMax - 5, kMin + 4), 10);   // wrapped forwards
  EXPECT_EQ(mbot_encoder_tick_delta(kMin + 4, kMax - 5), -10);  // wrapped backwards
  EXPECT_EQ(mbot_encoder_tick_delta(kMin, kMax), -1);
  EXPECT_EQ(mbot_encoder_tick_delta(0, kMin), kMin);
  EXPECT_EQ(mbot_encoder_tick_delta(-7, -7), 0);

  constexpr int64_t kMax64 = std::numeric_limits<int64_t>::max();
  constexpr int64_t kMin64 = std::numeric_limits<int64_t>::min();
  EXPECT_EQ(mbot_encoder_tick_delta64(kMax64 - 1, kMin64 + 2), 4);
  EXPECT_EQ(mbot_encoder_tick_delta64(kMin64 + 2, kMax64 - 1), -4);
  // A 64-bit count through the 32-bit API: its low 32 bits give the same delta.
  const int64_t before = (int64_t{1} << 32) - 3;
  const int64_t after = (int64_t{1} << 32) + 9;
  auto low32 = [](int64_t v) { return static_cast<int32_t>(static_cast<uint32_t>(v)); };
  EXPECT_EQ(mbot_encoder_tick_delta(low32(before), low32(after)), 12);
}

TEST(Encoder, UpdateGivesTravelAndSpeedAcrossAWrap) {
  const mbot_encoder_params_t p = mbot_encoder_default_params();
  mbot_encoder_t enc;
  ASSERT_EQ(mbot_encoder_init(&enc, &p), MBOT_OK);
  float ds = 1.0f;
  float v = 1.0f;
  const int32_t start = std::numeric_limits<int32_t>::max() - 100;
  ASSERT_EQ(mbot_encoder_update(&enc, start, 0.01f, &ds, &v), MBOT_OK);
  EXPECT_EQ(ds, 0.0f);  // first read only seeds
  EXPECT_EQ(v, 0.0f);
  const int32_t wrapped = static_cast<int32_t>(static_cast<uint32_t>(start) + 300u);
  ASSERT_EQ(mbot_encoder_update(&enc, wrapped, 0.02f, &ds, &v), MBOT_OK);
  EXPECT_NEAR(ds, mbot_encoder_ticks_to_m(&p, 300), 1e-7f);
  EXPECT_NEAR(v, ds / 0.02f, 1e-6f);
  EXPECT_GT(v, 0.0f);
}

TEST(Encoder, ReversedPolarityFlipsSpeed) {
  mbot_encoder_params_t p = mbot_encoder_default_params();
  p.polarity = -1;
  mbot_encoder_t enc;
  ASSERT_EQ(mbot_encoder_init(&enc, &p), MBOT_OK);
  float v = 0.0f;
  ASSERT_EQ(mbot_encoder_update(&enc, 0, 0.01f, nullptr, &v), MBOT_OK);
  ASSERT_EQ(mbot_encoder_update(&enc, 50, 0.01f, nullptr, &v), MBOT_OK);
  EXPECT_LT(v, 0.0f);
}

TEST(Encoder, BadDtIsRefusedWithoutConsumingTheCount) {
  const mbot_encoder_params_t p = mbot_encoder_default_params();
  mbot_encoder_t enc;
  ASSERT_EQ(mbot_encoder_init(&enc, &p), MBOT_OK);
  float ds = 0.0f;
  ASSERT_EQ(mbot_encoder_update(&enc, 1000, 0.01f, &ds, nullptr), MBOT_OK);
  EXPECT_EQ(mbot_encoder_update(&enc, 1100, 0.0f, &ds, nullptr), MBOT_ERR_BAD_DT);
  EXPECT_EQ(mbot_encoder_update(&enc, 1100, std::nanf(""), &ds, nullptr), MBOT_ERR_BAD_DT);
  EXPECT_EQ(mbot_encoder_update(&enc, 1100, 1e-44f, &ds, nullptr), MBOT_ERR_BAD_DT);
  EXPECT_EQ(enc.last_ticks, 1000);
  ASSERT_EQ(mbot_encoder_update(&enc, 1100, 0.01f, &ds, nullptr), MBOT_OK);
  EXPECT_NEAR(ds, mbot_encoder_ticks_to_m(&p, 100), 1e-7f);
  mbot_encoder_reset(&enc);
  ASSERT_EQ(mbot_encoder_update(&enc, 5000, 0.01f, &ds, nullptr), MBOT_OK);
  EXPECT_EQ(ds, 0.0f);
}

TEST(Encoder, InvalidParamsAreRefused) {
  mbot_encoder_t enc;
  mbot_encoder_params_t p = mbot_encoder_default_params();
  p.polarity = 0;
  EXPECT_EQ(mbot_encoder_init(&enc, &p), MBOT_ERR_BAD_PARAM);
  p = mbot_encoder_default_params();
  p.ticks_per_rev = 0;
  EXPECT_EQ(mbot_encoder_init(&enc, &p), MBOT_ERR_BAD_PARAM);
  p = mbot_encoder_default_params();
  p.wheel_radius_m = std::nanf("");
  EXPECT_EQ(mbot_encoder_init(&enc, &p), MBOT_ERR_BAD_PARAM);
  EXPECT_EQ(mbot_encoder_init(nullptr, &p), MBOT_ERR_NULL);
}

}  // namespace
