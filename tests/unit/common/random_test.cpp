#include "botlab/common/random.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace botlab {
namespace {

uint64_t first_draw(Rng rng) { return rng.below(UINT64_MAX); }

TEST(Random, Fnv1aMatchesThePublishedVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Random, NamedStreamsAreDistinctAndReproducible) {
  std::set<uint64_t> firsts;
  const char* names[] = {"left_motor", "right_motor", "gyro", "gyro_bias", "lidar_range", "lidar_dropout"};
  for (const char* name : names) {
    firsts.insert(first_draw(Rng(7, name)));
    EXPECT_EQ(first_draw(Rng(7, name)), first_draw(Rng(7, name)));
  }
  firsts.insert(first_draw(Rng(7)));
  EXPECT_EQ(firsts.size(), 7u);
  EXPECT_NE(first_draw(Rng(7, "gyro")), first_draw(Rng(8, "gyro")));
  EXPECT_NE(first_draw(Rng(7, "respread", 0)), first_draw(Rng(7, "respread", 1)));
  EXPECT_EQ(first_draw(Rng(7, "respread")), first_draw(Rng(7, "respread", 0)));
  EXPECT_THROW(Rng(7, ""), std::invalid_argument);
}

TEST(Random, TheMainStreamIsTheEngineSeededWithTheSeed) {
  Rng rng(42);
  std::mt19937_64 engine(42);
  EXPECT_EQ(rng.uniform01(), static_cast<double>(engine() >> 11) * 0x1.0p-53);
}

TEST(Random, NamedStreamsAreUncorrelated) {
  // Two streams of one seed: the sample correlation of 100000 uniforms is near 0 (its standard
  // error is 1/sqrt(n) ~ 0.003).
  Rng a(1, "a");
  Rng b(1, "b");
  const int n = 100000;
  double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.uniform01();
    const double y = b.uniform01();
    sa += x;
    sb += y;
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  const double cov = sab / n - (sa / n) * (sb / n);
  const double corr = cov / std::sqrt((saa / n - (sa / n) * (sa / n)) * (sbb / n - (sb / n) * (sb / n)));
  EXPECT_LT(std::abs(corr), 0.015);
}

TEST(Random, UniformStaysInItsRange) {
  Rng rng(3, "uniform");
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform01();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    const double v = rng.uniform(-2.0, 5.0);
    EXPECT_GE(v, -2.0);
    EXPECT_LT(v, 5.0);
    EXPECT_LT(rng.below(7), 7u);
  }
}

TEST(Random, GaussianHasTheRequestedMoments) {
  Rng rng(3, "gaussian");
  double sum = 0.0;
  double sum2 = 0.0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double x = rng.gaussian(2.0);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / count, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / count), 2.0, 0.02);
  EXPECT_EQ(rng.gaussian(0.0), 0.0);
}

TEST(Random, BernoulliEdgesAndRate) {
  Rng rng(4, "bernoulli");
  EXPECT_FALSE(rng.bernoulli(0.0));
  EXPECT_FALSE(rng.bernoulli(-1.0));
  EXPECT_TRUE(rng.bernoulli(1.0));
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.bernoulli(0.1);
  EXPECT_NEAR(hits / 100000.0, 0.1, 0.005);
}

TEST(Random, TheEdgesOfBernoulliDoNotDraw) {
  Rng drawn(5, "edges");
  Rng reference(5, "edges");
  EXPECT_TRUE(drawn.bernoulli(1.0));
  EXPECT_FALSE(drawn.bernoulli(0.0));
  EXPECT_EQ(drawn.uniform01(), reference.uniform01());
}

}  // namespace
}  // namespace botlab
