// Loop schedule, execution statistics, LED codes and the quadrature decoder.
#include <gtest/gtest.h>

#include <cstdint>

#include "mbot_app/led_pattern.h"
#include "mbot_app/loop_timing.h"
#include "mbot_app/quadrature.h"

namespace {

TEST(LoopSchedule, DeadlinesStayOnTheGridWhateverTheLoopTakes) {
  mbot_loop_schedule_t s;
  ASSERT_TRUE(mbot_loop_schedule_start(&s, 10000u, 5u));
  uint64_t now = 5u;
  for (uint64_t k = 1; k <= 1000; ++k) {
    now = s.next_deadline_us + (k * 37u) % 9000u;  // woken late by up to 9 ms, never a period
    const uint64_t next = mbot_loop_schedule_advance(&s, now);
    EXPECT_EQ(next, 5u + (k + 1u) * 10000u);
  }
  EXPECT_EQ(s.overruns, 0u);
}

TEST(LoopSchedule, ALateLoopSkipsAheadAndCountsWhatItMissed) {
  mbot_loop_schedule_t s;
  ASSERT_TRUE(mbot_loop_schedule_start(&s, 10000u, 0u));
  // Deadline 10 ms fired, but the iteration ran until 35 ms: 20 and 30 ms are gone.
  EXPECT_EQ(mbot_loop_schedule_advance(&s, 35000u), 40000u);
  EXPECT_EQ(s.overruns, 2u);
  EXPECT_FALSE(mbot_loop_schedule_start(&s, 0u, 0u));
}

TEST(ExecStats, TracksWorstCaseAndMean) {
  mbot_exec_stats_t st;
  mbot_exec_stats_reset(&st);
  EXPECT_EQ(mbot_exec_stats_mean(&st), 0u);
  for (uint32_t c : {100u, 300u, 200u}) mbot_exec_stats_add(&st, c);
  EXPECT_EQ(st.max_cycles, 300u);
  EXPECT_EQ(st.last_cycles, 200u);
  EXPECT_EQ(mbot_exec_stats_mean(&st), 200u);
}

TEST(DownCounter24, ElapsedIsExactAcrossTheWrap) {
  EXPECT_EQ(mbot_down_counter24_elapsed(1000u, 400u), 600u);
  EXPECT_EQ(mbot_down_counter24_elapsed(100u, 0xFFFF00u), 100u + 0x100u);
  EXPECT_EQ(mbot_down_counter24_elapsed(5u, 5u), 0u);
}

int pulses_in_period(mbot_led_code_t code) {
  int rising = 0;
  bool last = false;
  for (uint64_t t = 0; t < MBOT_LED_PERIOD_US; t += 1000u) {
    const bool on = mbot_led_is_on(code, 4u * MBOT_LED_PERIOD_US + t);
    if (on && !last) ++rising;
    last = on;
  }
  return rising;
}

TEST(LedPattern, EachCodeBlinksItsNumberOfTimesPerPeriod) {
  EXPECT_EQ(pulses_in_period(MBOT_LED_HEARTBEAT), 1);
  EXPECT_EQ(pulses_in_period(MBOT_LED_CALIB_INVALID), 2);
  EXPECT_EQ(pulses_in_period(MBOT_LED_IMU_MISSING), 3);
  EXPECT_EQ(pulses_in_period(MBOT_LED_FRAM_MISSING), 4);
  EXPECT_EQ(pulses_in_period(MBOT_LED_IMU_NOT_LOADED), 6);
  EXPECT_EQ(pulses_in_period(MBOT_LED_CALIBRATING), 10);  // 5 Hz over 2 s
}

TEST(LedPattern, TheMostSevereConditionWins) {
  EXPECT_EQ(mbot_led_select(true, true, true, true, true), MBOT_LED_IMU_MISSING);
  EXPECT_EQ(mbot_led_select(false, true, true, true, true), MBOT_LED_IMU_NOT_LOADED);
  EXPECT_EQ(mbot_led_select(false, false, true, true, true), MBOT_LED_FRAM_MISSING);
  EXPECT_EQ(mbot_led_select(false, false, false, true, true), MBOT_LED_CALIB_INVALID);
  EXPECT_EQ(mbot_led_select(false, false, false, false, true), MBOT_LED_CALIBRATING);
  EXPECT_EQ(mbot_led_select(false, false, false, false, false), MBOT_LED_HEARTBEAT);
}

// Levels (A, B) along the forward Gray sequence 00 -> 01 -> 11 -> 10.
const uint32_t kA[4] = {0, 0, 1, 1};
const uint32_t kB[4] = {0, 1, 1, 0};

TEST(Quadrature, CountsEveryEdgeWithItsDirection) {
  mbot_quadrature_t q;
  mbot_quadrature_init(&q, 0, 0);
  for (int i = 1; i <= 400; ++i) mbot_quadrature_update(&q, kA[i % 4], kB[i % 4]);
  EXPECT_EQ(q.count, 400);
  for (int i = 399; i >= 0; --i) mbot_quadrature_update(&q, kA[i % 4], kB[i % 4]);
  EXPECT_EQ(q.count, 0);
  mbot_quadrature_update(&q, 0, 0);  // no change
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.errors, 0u);
}

TEST(Quadrature, AMissedEdgeCountsNothingAndIsReported) {
  mbot_quadrature_t q;
  mbot_quadrature_init(&q, 0, 0);
  mbot_quadrature_update(&q, 1, 1);  // 00 -> 11: two steps at once
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.errors, 1u);
  mbot_quadrature_update(&q, 1, 0);  // 11 -> 10 is forward again
  EXPECT_EQ(q.count, 1);
}

TEST(Quadrature, CounterWrapsModulo2To32) {
  mbot_quadrature_t q;
  mbot_quadrature_init(&q, 0, 0);
  q.count = INT32_MAX;
  mbot_quadrature_update(&q, 0, 1);
  EXPECT_EQ(q.count, INT32_MIN);
}

}  // namespace
