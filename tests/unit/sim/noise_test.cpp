#include "sim/lib/noise.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace botlab::sim {
namespace {

TEST(Noise, StreamsOfOneSeedAreDistinctAndReproducible) {
  std::set<uint64_t> seeds;
  for (auto s : {NoiseStream::kLeftMotor, NoiseStream::kRightMotor, NoiseStream::kGyro, NoiseStream::kGyroBias,
                 NoiseStream::kLidarRange, NoiseStream::kLidarDropout}) {
    seeds.insert(derive_seed(7, s));
    EXPECT_EQ(derive_seed(7, s), derive_seed(7, s));
  }
  EXPECT_EQ(seeds.size(), 6u);
  EXPECT_NE(derive_seed(7, NoiseStream::kGyro), derive_seed(8, NoiseStream::kGyro));
}

TEST(Noise, SameSeedSameDraws) {
  NoiseSource a(1, NoiseStream::kGyro);
  NoiseSource b(1, NoiseStream::kGyro);
  NoiseSource other(1, NoiseStream::kLidarRange);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double u = a.uniform01();
    EXPECT_EQ(u, b.uniform01());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_EQ(a.gaussian(1.0), b.gaussian(1.0));
    differs = differs || other.uniform01() != u;
  }
  EXPECT_TRUE(differs);
}

TEST(Noise, GaussianHasTheRequestedMoments) {
  NoiseSource n(3, NoiseStream::kLidarRange);
  double sum = 0.0;
  double sum2 = 0.0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double x = n.gaussian(2.0);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / count, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / count), 2.0, 0.02);
  EXPECT_EQ(n.gaussian(0.0), 0.0);
}

TEST(Noise, BernoulliEdgesAndRate) {
  NoiseSource n(4, NoiseStream::kLidarDropout);
  EXPECT_FALSE(n.bernoulli(0.0));
  EXPECT_TRUE(n.bernoulli(1.0));
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += n.bernoulli(0.1);
  EXPECT_NEAR(hits / 100000.0, 0.1, 0.005);
}

}  // namespace
}  // namespace botlab::sim
