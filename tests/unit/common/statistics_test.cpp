#include "botlab/common/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace botlab {
namespace {

TEST(Statistics, MedianOfAnOddCountIsTheMiddleValue) {
  EXPECT_EQ(median({5.0, 1.0, 9.0}), 5.0);
  EXPECT_EQ(median({7.0}), 7.0);
}

TEST(Statistics, MedianOfAnEvenCountIsTheMeanOfTheTwoMiddleValues) {
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({-1.0, 1.0}), 0.0);
  EXPECT_EQ(median({2.0, 2.0, 9.0, 2.0}), 2.0);
}

TEST(Statistics, PercentileInterpolatesLinearlyBetweenClosestRanks) {
  const std::vector<double> v{40.0, 10.0, 30.0, 20.0, 50.0};  // sorted: 10 20 30 40 50
  EXPECT_EQ(percentile(v, 0.0), 10.0);
  EXPECT_EQ(percentile(v, 1.0), 50.0);
  EXPECT_EQ(percentile(v, 0.5), 30.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.9), 46.0);    // position 3.6: 40 + 0.6 * 10
  EXPECT_DOUBLE_EQ(*percentile(v, 0.125), 15.0);  // position 0.5
  // Monotone in the fraction, and within the range of the values.
  double previous = -std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 100; ++k) {
    const double p = *percentile(v, k / 100.0);
    EXPECT_GE(p, previous);
    EXPECT_GE(p, 10.0);
    EXPECT_LE(p, 50.0);
    previous = p;
  }
}

TEST(Statistics, MeanIsTheSumOverTheCount) {
  EXPECT_EQ(mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_EQ(mean({-2.5}), -2.5);
}

TEST(Statistics, NthSmallestIsTheSampleAtThatRank) {
  const std::vector<double> v{40.0, 10.0, 30.0, 20.0, 50.0};
  EXPECT_EQ(nth_smallest(v, 0), 10.0);
  EXPECT_EQ(nth_smallest(v, 3), 40.0);
  EXPECT_EQ(nth_smallest(v, 4), 50.0);
  EXPECT_FALSE(nth_smallest(v, 5));
  EXPECT_FALSE(nth_smallest({}, 0));
  EXPECT_THROW(nth_smallest({1.0, std::nan("")}, 0), std::invalid_argument);
}

TEST(Statistics, EmptyInputHasNoPercentile) {
  EXPECT_FALSE(mean({}));
  EXPECT_FALSE(median({}));
  EXPECT_FALSE(percentile({}, 0.9));
  EXPECT_FALSE(median_us({}));
}

TEST(Statistics, BadFractionOrNaNIsAProgrammingError) {
  EXPECT_THROW(percentile({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(median({1.0, std::nan("")}), std::invalid_argument);
}

TEST(Statistics, MedianOfMicrosecondsRoundsToTheNearestMicrosecond) {
  EXPECT_EQ(median_us({160000, 159000, 161000}), 160000);
  EXPECT_EQ(median_us({100, 103}), 102);  // 101.5, a half away from zero
  EXPECT_EQ(median_us({-100, -103}), -102);
  // Unix-epoch magnitudes (a utime of 0 against a log timestamp) stay exact.
  EXPECT_EQ(median_us({1700000000123456, 1700000000123458}), 1700000000123457);
}

}  // namespace
}  // namespace botlab
