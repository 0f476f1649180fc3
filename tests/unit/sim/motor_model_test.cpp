#include "sim/lib/motor_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace botlab::sim {
namespace {

MotorOptions quiet() {
  MotorOptions o;
  o.noise_fraction = 0.0;
  return o;
}

WheelMotor left_motor(const MotorOptions& o, uint64_t seed = 1) {
  return WheelMotor(o.left, o, Rng(seed, "left_motor"));
}

TEST(WheelMotor, SteadyStateFollowsTheAffineFitWithADeadband) {
  const MotorOptions o = quiet();
  const WheelMotor m = left_motor(o);
  // Report fit: speed = 0.9977 duty - 0.07, zero speed below duty ~0.0702.
  EXPECT_NEAR(m.steady_state_speed_mps(0.5), 0.9977 * 0.5 - 0.07, 1e-6);
  EXPECT_NEAR(m.steady_state_speed_mps(-0.5), -(0.9977 * 0.5 - 0.07), 1e-6);
  EXPECT_EQ(m.steady_state_speed_mps(0.05), 0.0);
  EXPECT_EQ(m.steady_state_speed_mps(-0.05), 0.0);
  EXPECT_EQ(m.steady_state_speed_mps(0.0), 0.0);
}

TEST(WheelMotor, DutySaturatesAtFullScale) {
  const WheelMotor m = left_motor(quiet());
  EXPECT_DOUBLE_EQ(m.steady_state_speed_mps(3.0), m.steady_state_speed_mps(1.0));
  EXPECT_DOUBLE_EQ(m.steady_state_speed_mps(-3.0), m.steady_state_speed_mps(-1.0));
}

TEST(WheelMotor, NonFiniteDutyIsMotorOff) {
  WheelMotor m = left_motor(quiet());
  EXPECT_EQ(m.steady_state_speed_mps(std::nan("")), 0.0);
  EXPECT_EQ(m.steady_state_speed_mps(INFINITY), 0.0);
  for (int i = 0; i < 100; ++i) m.step(std::nan(""), 0.001);
  EXPECT_EQ(m.speed_mps(), 0.0);
}

TEST(WheelMotor, BatteryVoltageScalesTheEffectiveDuty) {
  MotorOptions half = quiet();
  half.battery_voltage_v = 6.0;
  const WheelMotor sagging = left_motor(half);
  const WheelMotor nominal = left_motor(quiet());
  EXPECT_NEAR(sagging.steady_state_speed_mps(1.0), nominal.steady_state_speed_mps(0.5), 1e-12);
  // The deadband widens in duty: 0.1 duty still turns at 12 V but not at 6 V.
  EXPECT_GT(nominal.steady_state_speed_mps(0.1), 0.0);
  EXPECT_EQ(sagging.steady_state_speed_mps(0.1), 0.0);
}

TEST(WheelMotor, StepResponseIsFirstOrder) {
  const MotorOptions o = quiet();
  WheelMotor m = left_motor(o);
  const double target = m.steady_state_speed_mps(0.6);
  const double dt = 0.001;
  const int steps_per_tau = static_cast<int>(std::lround(o.time_constant_s / dt));
  for (int i = 0; i < steps_per_tau; ++i) m.step(0.6, dt);
  EXPECT_NEAR(m.speed_mps(), target * (1.0 - std::exp(-1.0)), 1e-9);
  for (int i = 0; i < 4 * steps_per_tau; ++i) m.step(0.6, dt);
  EXPECT_NEAR(m.speed_mps(), target * (1.0 - std::exp(-5.0)), 1e-9);
  // The response does not depend on the step size.
  WheelMotor coarse = left_motor(o);
  for (int i = 0; i < 5; ++i) coarse.step(0.6, o.time_constant_s);
  EXPECT_NEAR(coarse.speed_mps(), m.speed_mps(), 1e-9);
}

TEST(WheelMotor, NoiseIsProportionalToSpeedAndZeroAtRest) {
  MotorOptions o;
  o.noise_fraction = 0.05;
  WheelMotor m = left_motor(o, 3);
  const double target = m.steady_state_speed_mps(0.5);
  for (int i = 0; i < 2000; ++i) m.step(0.5, 0.001);  // settle
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = m.step(0.5, 0.001);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, target, 0.01 * target);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.05 * target, 0.1 * 0.05 * target);
  WheelMotor still = left_motor(o, 3);
  for (int i = 0; i < 1000; ++i) still.step(0.0, 0.001);
  EXPECT_EQ(still.speed_mps(), 0.0);
}

TEST(WheelMotor, RejectsBadOptions) {
  MotorOptions o;
  o.time_constant_s = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = MotorOptions{};
  o.left.forward_intercept_mps = 0.1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = MotorOptions{};
  o.battery_voltage_v = -1.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::sim
