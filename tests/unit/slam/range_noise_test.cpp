#include "botlab/slam/range_noise.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "botlab/common/random.hpp"

namespace botlab::slam {
namespace {

// One scan from the origin of a square room of half-size `half_m` (four walls, four corners),
// one ray per `step_rad`, ranges with Gaussian noise of `noise_m`.
std::vector<ScanRay> room_scan(double half_m, double step_rad, double noise_m, Rng& rng) {
  std::vector<ScanRay> rays;
  for (double a = 0.0; a < 2.0 * kPi; a += step_rad) {
    const double c = std::cos(a), s = std::sin(a);
    const double range = half_m / std::max(std::abs(c), std::abs(s)) + rng.gaussian(noise_m);
    rays.push_back({{0.0, 0.0}, {range * c, range * s}, true});
  }
  return rays;
}

TEST(RangeNoise, RecoversTheNoiseOfRangesOnFlatWallsDespiteCorners) {
  for (const double noise_m : {0.002, 0.01, 0.02}) {
    RangeNoiseEstimator estimator;
    Rng rng(11);
    for (int scan = 0; scan < 30; ++scan) estimator.add(room_scan(1.5, 2.0 * kPi / 300.0, noise_m, rng));
    ASSERT_TRUE(estimator.sigma_m()) << noise_m;
    EXPECT_NEAR(*estimator.sigma_m(), noise_m, 0.1 * noise_m) << noise_m;
  }
}

TEST(RangeNoise, NoiseFreeFlatWallsGiveZero) {
  RangeNoiseEstimator estimator;
  Rng rng(1);
  estimator.add(room_scan(2.0, 0.01, 0.0, rng));
  ASSERT_TRUE(estimator.sigma_m());
  EXPECT_LT(*estimator.sigma_m(), 1e-4);
}

TEST(RangeNoise, NoEstimateBeforeEnoughSamplesAndMissesAreNotSamples) {
  RangeNoiseEstimator estimator;
  EXPECT_FALSE(estimator.sigma_m());
  std::vector<ScanRay> rays;
  for (int k = 0; k < 100; ++k) rays.push_back({{0.0, 0.0}, {1.0, -0.5 + 0.01 * k}, false});
  EXPECT_EQ(estimator.add(rays), 0u);
  // Rays too far apart to lie on one surface give no samples either.
  rays.clear();
  for (int k = 0; k < 100; ++k) rays.push_back({{0.0, 0.0}, {1.0, -5.0 + 0.5 * k}, true});
  EXPECT_EQ(estimator.add(rays), 0u);
  EXPECT_FALSE(estimator.sigma_m());
}

TEST(RangeNoise, RefusesBadOptions) {
  RangeNoiseOptions o;
  o.max_half_chord_m = o.min_half_chord_m;
  EXPECT_THROW(RangeNoiseEstimator{o}, std::invalid_argument);
  o = {};
  o.min_cos_incidence = 0.0;
  EXPECT_THROW(RangeNoiseEstimator{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam
