#include "sim/lib/slip_model.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace botlab::sim {
namespace {

SlipOptions noise_only(double std) {
  SlipOptions o;
  o.noise_std = std;
  o.noise_std_per_mps2 = 0.0;
  o.noise_std_per_radps = 0.0;
  return o;
}

// Sample std of the left wheel's slip over n steps of 1 ms under constant demands.
double left_std(SlipModel& m, int n, double accel_mps2, double turn_radps) {
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = m.step(i * 1000, 1e-3, accel_mps2, accel_mps2, turn_radps).left;
    sum += s;
    sum2 += s * s;
  }
  const double mean = sum / n;
  return std::sqrt(sum2 / n - mean * mean);
}

TEST(SlipModel, WithoutNoiseItIsTheConstantPlusTheEvents) {
  SlipOptions o = noise_only(0.0);
  o.left_fraction = 0.1;
  o.events.push_back({1.0, 0.5, 0.95, 0.3});
  SlipModel m(o, 7);
  const WheelSlip before = m.step(999999, 1e-3, 5.0, 5.0, 3.0);
  EXPECT_EQ(before.left, 0.1);
  EXPECT_EQ(before.right, 0.0);
  const WheelSlip during = m.step(1000000, 1e-3, 5.0, 5.0, 3.0);
  EXPECT_EQ(during.left, 1.0);  // 0.1 + 0.95, capped
  EXPECT_EQ(during.right, 0.3);
  EXPECT_EQ(m.step(1500000, 1e-3, 0.0, 0.0, 0.0).right, 0.0);  // the event has ended
}

TEST(SlipModel, RandomSlipHasTheStationaryStdAtAnyStep) {
  SlipModel fine(noise_only(0.01), 3);
  EXPECT_NEAR(left_std(fine, 400000, 0.0, 0.0), 0.01, 0.001);  // 400 s, 8000 correlation times
  // Steps of 10 ms: same statistics (exact OU discretisation).
  SlipModel coarse(noise_only(0.01), 3);
  double sum2 = 0.0;
  for (int i = 0; i < 40000; ++i) {
    const double s = coarse.step(i * 10000, 1e-2, 0.0, 0.0, 0.0).left;
    sum2 += s * s;
  }
  EXPECT_NEAR(std::sqrt(sum2 / 40000), 0.01, 0.001);
}

TEST(SlipModel, SlipGrowsWithAccelerationAndTurning) {
  SlipOptions o = noise_only(0.001);
  o.noise_std_per_mps2 = 0.004;
  o.noise_std_per_radps = 0.002;
  SlipModel steady(o, 5);
  SlipModel accelerating(o, 5);
  SlipModel turning(o, 5);
  const double s0 = left_std(steady, 200000, 0.0, 0.0);
  const double sa = left_std(accelerating, 200000, 1.0, 0.0);  // 0.001 + 0.004 x 1
  const double sw = left_std(turning, 200000, 0.0, 2.0);       // 0.001 + 0.002 x 2
  EXPECT_NEAR(s0, 0.001, 2e-4);
  EXPECT_NEAR(sa, 0.005, 6e-4);
  EXPECT_NEAR(sw, 0.005, 6e-4);
}

TEST(SlipModel, SameSeedSameSlipOtherSeedOther) {
  const SlipOptions o;  // realistic
  SlipModel a(o, 11);
  SlipModel b(o, 11);
  SlipModel c(o, 12);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const WheelSlip sa = a.step(i * 1000, 1e-3, 0.3, -0.2, 0.5);
    const WheelSlip sb = b.step(i * 1000, 1e-3, 0.3, -0.2, 0.5);
    const WheelSlip sc = c.step(i * 1000, 1e-3, 0.3, -0.2, 0.5);
    ASSERT_EQ(sa.left, sb.left);
    ASSERT_EQ(sa.right, sb.right);
    differs = differs || sa.left != sc.left;
  }
  EXPECT_TRUE(differs);
}

TEST(SlipModel, NonFiniteDemandsDoNotPoisonTheSlip) {
  SlipModel m(SlipOptions{}, 1);
  for (int i = 0; i < 10; ++i) {
    const WheelSlip s = m.step(i * 1000, 1e-3, std::nan(""), INFINITY, std::nan(""));
    ASSERT_TRUE(std::isfinite(s.left) && std::isfinite(s.right));
  }
}

TEST(SlipModel, RejectsBadOptions) {
  SlipOptions o;
  o.noise_std = -0.1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = SlipOptions{};
  o.noise_correlation_s = 0.0;
  EXPECT_THROW(SlipModel(o, 1), std::invalid_argument);
  o = SlipOptions{};
  o.left_fraction = 1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = SlipOptions{};
  o.events.push_back({0.0, -1.0, 0.5, 0.5});
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::sim
