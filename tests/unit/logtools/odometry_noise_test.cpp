// Synthesized odometry (Probabilistic Robotics table 5.6 run forwards): exact without noise,
// noise statistics as documented, short moves as pure rotations, reversing as backward motion,
// and the same odometry for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "botlab/logtools/carmen/odometry_noise.hpp"

namespace botlab::carmen {
namespace {

// A trajectory with every kind of motion: forward, backward, turns on the spot, tiny jitter.
std::vector<Pose2> mixed_trajectory(uint64_t seed, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose2> poses{{2.0, -1.0, 0.3}};
  for (std::size_t i = 1; i < n; ++i) {
    const Pose2& p = poses.back();
    OdometryMotion m;
    switch (i % 4) {
      case 0: m = {0.2 * u(rng), 1.0 + 0.5 * u(rng), 0.0, 0.3 * u(rng)}; break;   // forward
      case 1: m = {0.2 * u(rng), -0.5 + 0.2 * u(rng), 0.0, 0.2 * u(rng)}; break;  // backward
      case 2: m = {0.0, 0.002 * u(rng), 0.002 * u(rng), 1.2 * u(rng)}; break;     // turn, mm jitter
      default: m = {1.3 * u(rng), 0.1 * u(rng), 0.0, -1.3 * u(rng)}; break;       // sharp turns
    }
    poses.push_back(apply_motion(p, m));
  }
  return poses;
}

TEST(OdometryNoise, ZeroNoiseReproducesTheReferenceExactly) {
  OdometryNoiseOptions o;
  o.trans_std_per_m = 0.0;
  o.rot_std_per_rad = 0.0;
  const auto reference = mixed_trajectory(3, 5000);
  const auto odometry = synthesize_odometry(reference, o, 11);
  ASSERT_EQ(odometry.size(), reference.size());
  double worst_m = 0.0, worst_rad = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    worst_m = std::max(worst_m, distance(odometry[i], reference[i]));
    worst_rad = std::max(worst_rad, std::fabs(angle_diff(odometry[i].theta, reference[i].theta)));
  }
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_rad, 1e-12);
}

TEST(OdometryNoise, ForwardMotionDecomposes) {
  const Pose2 a{1.0, 1.0, 0.5};
  const Pose2 b = apply_motion(a, {0.2, 1.5, 0.0, -0.4});
  const OdometryMotion m = decompose_motion(a, b, 0.01);
  EXPECT_NEAR(m.rot1_rad, 0.2, 1e-12);
  EXPECT_NEAR(m.trans_m, 1.5, 1e-12);
  EXPECT_NEAR(m.rot2_rad, -0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m.lateral_m, 0.0);
}

TEST(OdometryNoise, BackwardMotionIsBackwardNotAHalfTurn) {
  const Pose2 a{0.0, 0.0, 0.0};
  const Pose2 b{-0.8, 0.05, 0.02};  // reversing, slightly left
  const OdometryMotion m = decompose_motion(a, b, 0.01);
  EXPECT_LT(m.trans_m, 0.0);
  EXPECT_NEAR(std::fabs(m.trans_m), std::hypot(0.8, 0.05), 1e-12);
  EXPECT_LT(std::fabs(m.rot1_rad), 0.1);
  EXPECT_LT(std::fabs(m.rot2_rad), 0.1);
  // So its heading noise is 5 % of a small turn, not of two half turns.
  const OdometryMotionStd s = motion_noise_std(m, OdometryNoiseOptions{});
  EXPECT_LT(s.rot1_rad, 0.005);
  EXPECT_LT(s.rot2_rad, 0.005);
  EXPECT_NEAR(s.trans_m, 0.05 * std::hypot(0.8, 0.05), 1e-12);
}

TEST(OdometryNoise, AFewMillimetresArePureRotation) {
  const Pose2 a{0.0, 0.0, 0.0};
  const Pose2 b{-0.002, -0.003, 0.6};  // 3.6 mm towards 236 deg, turning 0.6 rad
  const OdometryMotion m = decompose_motion(a, b, 0.01);
  EXPECT_DOUBLE_EQ(m.rot1_rad, 0.0);
  EXPECT_NEAR(m.rot2_rad, 0.6, 1e-12);
  EXPECT_NEAR(m.trans_m, -0.002, 1e-12);
  EXPECT_NEAR(m.lateral_m, -0.003, 1e-12);
  const Pose2 back = apply_motion(a, m);
  EXPECT_NEAR(distance(back, b), 0.0, 1e-12);
  // Heading noise: 5 % of the 0.6 rad turn, whatever direction the millimetres point.
  const OdometryMotionStd s = motion_noise_std(m, OdometryNoiseOptions{});
  EXPECT_DOUBLE_EQ(s.rot1_rad, 0.0);
  EXPECT_NEAR(s.rot2_rad, 0.03, 1e-12);
}

// Many noisy copies of one motion: the perturbed parts are unbiased with the documented
// standard deviations. With N samples the sample mean is within 4 sigma / sqrt(N) and the
// sample standard deviation within 4 sigma / sqrt(2N) of the model's (both fail by chance with
// probability about 1e-4; the seed is fixed, so the test is repeatable).
void expect_statistics(const OdometryMotion& motion, const OdometryNoiseOptions& options) {
  constexpr int kSamples = 40000;
  Rng rng(2024);
  const OdometryMotionStd model = motion_noise_std(motion, options);
  double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0};
  for (int i = 0; i < kSamples; ++i) {
    const OdometryMotion m = perturb_motion(motion, options, rng);
    const double signed_length = std::copysign(std::hypot(m.trans_m, m.lateral_m), m.trans_m);
    const double err[3] = {m.rot1_rad - motion.rot1_rad, signed_length - motion.trans_m, m.rot2_rad - motion.rot2_rad};
    for (int k = 0; k < 3; ++k) {
      sum[k] += err[k];
      sum_sq[k] += err[k] * err[k];
    }
  }
  const double sigma[3] = {model.rot1_rad, model.trans_m, model.rot2_rad};
  const char* names[3] = {"rot1", "trans", "rot2"};
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / kSamples;
    const double stddev = std::sqrt(sum_sq[k] / kSamples - mean * mean);
    EXPECT_LT(std::fabs(mean), 4.0 * sigma[k] / std::sqrt(kSamples)) << names[k];
    EXPECT_NEAR(stddev, sigma[k], 4.0 * sigma[k] / std::sqrt(2.0 * kSamples)) << names[k];
  }
}

TEST(OdometryNoise, NoiseStatisticsMatchTheModel) {
  const OdometryMotion motion{0.4, 1.2, 0.0, -0.25};
  OdometryNoiseOptions o;  // 5 % and 5 %
  const OdometryMotionStd s = motion_noise_std(motion, o);
  EXPECT_NEAR(s.rot1_rad, 0.05 * 0.4, 1e-15);
  EXPECT_NEAR(s.trans_m, 0.05 * 1.2, 1e-15);
  EXPECT_NEAR(s.rot2_rad, 0.05 * 0.25, 1e-15);
  expect_statistics(motion, o);
  // Backwards, and with the cross terms of PR's alpha2 and alpha4.
  o.rot_std_per_m = 0.02;
  o.trans_std_per_rad = 0.01;
  const OdometryMotion backward{-0.3, -0.9, 0.0, 0.5};
  const OdometryMotionStd c = motion_noise_std(backward, o);
  EXPECT_NEAR(c.rot1_rad, std::hypot(0.05 * 0.3, 0.02 * 0.9), 1e-15);
  EXPECT_NEAR(c.trans_m, std::hypot(0.05 * 0.9, 0.01 * std::hypot(0.3, 0.5)), 1e-15);
  EXPECT_NEAR(c.rot2_rad, std::hypot(0.05 * 0.5, 0.02 * 0.9), 1e-15);
  expect_statistics(backward, o);
}

TEST(OdometryNoise, NoMotionNoNoise) {
  Rng rng(1);
  const OdometryMotion still{};
  const OdometryMotion m = perturb_motion(still, OdometryNoiseOptions{}, rng);
  EXPECT_EQ(m.rot1_rad, 0.0);
  EXPECT_EQ(m.trans_m, 0.0);
  EXPECT_EQ(m.rot2_rad, 0.0);
}

TEST(OdometryNoise, TheSameSeedGivesTheSameOdometry) {
  const auto reference = mixed_trajectory(5, 500);
  const OdometryNoiseOptions o;
  const auto a = synthesize_odometry(reference, o, 42);
  const auto b = synthesize_odometry(reference, o, 42);
  const auto c = synthesize_odometry(reference, o, 43);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].theta, b[i].theta);
    differs = differs || a[i].x != c[i].x;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.front().x, reference.front().x);  // starts at the reference
}

TEST(OdometryNoise, CheckNamesTheBadField) {
  OdometryNoiseOptions o;
  o.rot_std_per_rad = -0.1;
  try {
    o.check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rot_std_per_rad"), std::string::npos);
  }
  o = {};
  o.trans_std_per_m = std::nan("");
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::carmen
