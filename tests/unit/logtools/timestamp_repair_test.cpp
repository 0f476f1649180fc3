// Timestamp repair: strictly increasing times, file order kept, good times untouched, repeats
// and backward steps spread into the gap to the next time, coarse clocks placed by their digits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "botlab/logtools/carmen/timestamp_repair.hpp"

namespace botlab::carmen {
namespace {

std::vector<TimedReading> readings(const std::vector<double>& values, double resolution = 1e-6) {
  std::vector<TimedReading> out;
  for (double v : values) out.push_back({{v, resolution}, -std::numeric_limits<double>::infinity()});
  return out;
}

void expect_strictly_increasing(const std::vector<TimestampUs>& t) {
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_LT(t[i - 1], t[i]) << "at " << i;
}

TEST(TimestampRepair, IncreasingTimesAreKeptExactly) {
  const auto r = repair_timestamps(readings({1.0, 1.5, 2.25, 10.0}));
  EXPECT_EQ(r.utimes, (std::vector<TimestampUs>{1000000, 1500000, 2250000, 10000000}));
  EXPECT_EQ(r.repaired(), 0u);
  EXPECT_EQ(r.moved, 0u);
  EXPECT_EQ(r.groups, 0u);
}

TEST(TimestampRepair, RepeatsAreSpreadEvenlyToTheNextTime) {
  const auto r = repair_timestamps(readings({1.0, 2.0, 2.0, 2.0, 2.0, 3.0}));
  EXPECT_EQ(r.utimes, (std::vector<TimestampUs>{1000000, 2000000, 2250000, 2500000, 2750000, 3000000}));
  EXPECT_EQ(r.repeated, 3u);
  EXPECT_EQ(r.backwards, 0u);
  EXPECT_EQ(r.groups, 1u);
  EXPECT_EQ(r.moved, 3u);
}

TEST(TimestampRepair, BackwardStepsKeepFileOrder) {
  // 1.9 is earlier than 2.0 before it: it stays after 2.0 and before 3.0.
  const auto r = repair_timestamps(readings({1.0, 2.0, 1.9, 3.0}));
  EXPECT_EQ(r.utimes, (std::vector<TimestampUs>{1000000, 2000000, 2500000, 3000000}));
  EXPECT_EQ(r.backwards, 1u);
  EXPECT_EQ(r.repeated, 0u);
}

TEST(TimestampRepair, ALastGroupContinuesAtTheMedianStep) {
  const auto r = repair_timestamps(readings({1.0, 1.5, 2.0, 2.5, 2.5, 2.5}));
  EXPECT_EQ(r.utimes, (std::vector<TimestampUs>{1000000, 1500000, 2000000, 2500000, 3000000, 3500000}));
  EXPECT_TRUE(r.extrapolated_last_group);
  EXPECT_DOUBLE_EQ(r.extrapolation_step_s, 0.5);
}

TEST(TimestampRepair, AllEqualUsesOneSecondSteps) {
  const auto r = repair_timestamps(readings({5.0, 5.0, 5.0}));
  EXPECT_EQ(r.utimes, (std::vector<TimestampUs>{5000000, 6000000, 7000000}));
}

TEST(TimestampRepair, CoarseClockIsPlacedWithinItsDigitsAndAfterPreciseEarlierLines) {
  // csail: six significant digits. 1.13486e+09 means [1134855000, 1134865000) s; a precise
  // line before the scans says they started after 1134863807.76.
  std::vector<TimedReading> r;
  const double bound = 1134863807.76;
  for (int i = 0; i < 4; ++i) r.push_back({{1.13486e9, 1e4}, bound});
  for (int i = 0; i < 2; ++i) r.push_back({{1.13487e9, 1e4}, bound});
  const auto out = repair_timestamps(r);
  expect_strictly_increasing(out.utimes);
  const double step = (1134865000.0 - bound) / 4.0;
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(us_to_seconds(out.utimes[static_cast<std::size_t>(i)]), bound + i * step, 1e-5);
  EXPECT_NEAR(us_to_seconds(out.utimes[4]), 1134865000.0, 1e-5);
  EXPECT_NEAR(us_to_seconds(out.utimes[5]), 1134865000.0 + step, 1e-5);
  EXPECT_EQ(out.repeated, 4u);
  EXPECT_EQ(out.groups, 2u);
}

TEST(TimestampRepair, ABoundOutsideTheDigitsIsIgnored) {
  // A fine clock: the bound (a line at 7 s) cannot move a 2.0 s reading.
  std::vector<TimedReading> r = readings({1.0, 2.0, 2.0, 3.0});
  for (auto& x : r) x.lower_bound_s = 7.0;
  const auto out = repair_timestamps(r);
  EXPECT_EQ(out.utimes, (std::vector<TimestampUs>{1000000, 2000000, 2500000, 3000000}));
}

TEST(TimestampRepair, RoundingCollisionsAreBumped) {
  const auto r = repair_timestamps(readings({1.0, 1.0, 1.0, 1.000001}));
  expect_strictly_increasing(r.utimes);
  EXPECT_GT(r.rounding_bumps, 0u);
}

TEST(TimestampRepair, RandomDamageAlwaysGivesIncreasingTimesAndKeepsGoodOnes) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v;
    double t = 100.0;
    for (int i = 0; i < 300; ++i) {
      const auto kind = rng() % 10;
      if (kind == 0 && !v.empty()) {
        v.push_back(v.back());  // repeat
      } else if (kind == 1 && !v.empty()) {
        v.push_back(v.back() - 0.001 * static_cast<double>(rng() % 1000));  // backwards
      } else {
        t += 0.001 * static_cast<double>(1 + rng() % 500);
        v.push_back(t);
      }
    }
    const auto r = repair_timestamps(readings(v));
    ASSERT_EQ(r.utimes.size(), v.size());
    expect_strictly_increasing(r.utimes);
    // A reading later than everything before and after-which nothing is earlier keeps its time.
    double max_before = -1.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const bool later_than_all_before = v[i] > max_before;
      const bool next_is_later = i + 1 == v.size() || v[i + 1] > v[i];
      if (later_than_all_before && next_is_later) {
        ASSERT_EQ(r.utimes[i], seconds_to_us(v[i])) << "trial " << trial << " at " << i;
      }
      max_before = std::max(max_before, v[i]);
    }
  }
}

}  // namespace
}  // namespace botlab::carmen
