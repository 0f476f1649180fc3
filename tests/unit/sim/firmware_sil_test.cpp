#include "sim/lib/firmware_sil.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/lib/scripts.hpp"
#include "sim/lib/simulation.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

constexpr TimestampUs kPeriod = 10000;  // 100 Hz

// Runs the firmware alone (sensors still) for `ticks` ticks from tick `first`, handing it
// `commands` on the first of them; returns the last tick.
FirmwareTick run_ticks(FirmwareSil& fw, int first, int ticks, const std::vector<MotorCommand>& commands) {
  FirmwareTick t;
  for (int i = 0; i < ticks; ++i) {
    const TimestampUs now = (first + i) * kPeriod;
    t = fw.tick(now, {}, i == 0 ? commands : std::vector<MotorCommand>{});
  }
  return t;
}

TEST(FirmwareSil, StartsStoppedUntilACommandArrives) {
  FirmwareSil fw{FirmwareOptions{}};
  const FirmwareTick t = run_ticks(fw, 0, 5, {});
  EXPECT_EQ(t.left.duty, 0.0);
  EXPECT_EQ(t.right.duty, 0.0);
  EXPECT_EQ(fw.counters().watchdog_stops, 0u);  // nothing to stop
}

TEST(FirmwareSil, ACommandDrivesBothWheelsForward) {
  FirmwareSil fw{FirmwareOptions{}};
  const FirmwareTick t = run_ticks(fw, 0, 5, {MotorCommand::body_velocity(0, 0.3, 0.0)});
  EXPECT_FALSE(t.watchdog_stopped);
  EXPECT_FLOAT_EQ(static_cast<float>(t.left.setpoint_mps), 0.3f);
  EXPECT_GT(t.left.duty, 0.0);
  EXPECT_GT(t.right.duty, 0.0);
  EXPECT_EQ(fw.counters().commands_accepted, 1u);
}

TEST(FirmwareSil, WatchdogStopsTheMotorsHalfASecondAfterTheLastCommand) {
  FirmwareSil fw{FirmwareOptions{}};
  fw.tick(0, {}, {MotorCommand::body_velocity(0, 0.3, 0.0)});
  // 0.49 s later still driving; at 0.5 s stopped.
  const FirmwareTick before = run_ticks(fw, 1, 49, {});
  EXPECT_EQ(before.utime, 49 * kPeriod);
  EXPECT_FALSE(before.watchdog_stopped);
  EXPECT_GT(before.left.duty, 0.0);
  const FirmwareTick at = fw.tick(50 * kPeriod, {}, {});
  EXPECT_TRUE(at.watchdog_stopped);
  EXPECT_EQ(at.left.duty, 0.0);
  EXPECT_EQ(at.right.duty, 0.0);
  EXPECT_EQ(fw.counters().watchdog_stops, 1u);
}

TEST(FirmwareSil, NonFiniteAndAbsurdCommandsAreIgnoredAndCounted) {
  FirmwareSil fw{FirmwareOptions{}};
  const double nan = std::nan("");
  const FirmwareTick t =
      run_ticks(fw, 0, 3,
                {MotorCommand::body_velocity(0, nan, 0.0), MotorCommand::body_velocity(0, 0.1, INFINITY),
                 MotorCommand::body_velocity(0, 1e6, 0.0), MotorCommand::body_velocity(0, 0.0, -1e6),
                 MotorCommand::wheel_duties(0, nan, 0.5)});
  EXPECT_EQ(fw.counters().commands_rejected, 5u);
  EXPECT_EQ(fw.counters().commands_accepted, 0u);
  EXPECT_EQ(t.left.duty, 0.0);  // rejected commands do not move the robot
  EXPECT_EQ(t.right.duty, 0.0);

  // A bad command in a good stream changes nothing: the last good setpoint stays.
  fw.tick(3 * kPeriod, {}, {MotorCommand::body_velocity(0, 0.2, 0.0), MotorCommand::body_velocity(0, nan, nan)});
  const FirmwareTick after = fw.tick(4 * kPeriod, {}, {});
  EXPECT_FLOAT_EQ(static_cast<float>(after.left.setpoint_mps), 0.2f);
  EXPECT_TRUE(std::isfinite(after.left.duty));
  EXPECT_EQ(fw.counters().commands_rejected, 6u);
}

TEST(FirmwareSil, WheelSetpointsAreLimited) {
  FirmwareOptions o;
  o.drive.max_wheel_mps = 0.5f;
  FirmwareSil fw{o};
  const FirmwareTick t = fw.tick(0, {}, {MotorCommand::body_velocity(0, 1.5, 0.0)});
  EXPECT_FLOAT_EQ(static_cast<float>(t.left.setpoint_mps), 0.5f);
  EXPECT_FLOAT_EQ(static_cast<float>(t.right.setpoint_mps), 0.5f);
}

TEST(FirmwareSil, RejectsBadOptions) {
  FirmwareOptions o;
  o.loop_rate_hz = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = FirmwareOptions{};
  o.loop_rate_hz = 30.0;  // 33333.3 us: not a whole number of microseconds
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = FirmwareOptions{};
  o.drive.wheel.duty_limit = 2.0f;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

TEST(FirmwareSil, TickTotalsApplyTheEncoderPolarity) {
  FirmwareSil fw{FirmwareOptions{}};
  EXPECT_EQ(fw.right_polarity(), -1);  // the MBot's right motor is mounted mirrored
  fw.tick(0, {100, -100, 0.0}, {});
  const FirmwareTick t = fw.tick(kPeriod, {150, -180, 0.0}, {});
  EXPECT_EQ(t.left_delta, 50);
  EXPECT_EQ(t.right_delta, 80);
  EXPECT_EQ(t.left_ticks, 50);
  EXPECT_EQ(t.right_ticks, 80);
  EXPECT_GT(t.left.measured_mps, 0.0);
  EXPECT_GT(t.right.measured_mps, 0.0);
}

TEST(FirmwareSil, ImuYawIsTheIntegratedGyro) {
  FirmwareSil fw{FirmwareOptions{}};
  FirmwareTick t;
  for (int i = 0; i < 100; ++i) t = fw.tick(i * kPeriod, {0, 0, 0.5}, {});
  EXPECT_NEAR(t.imu_yaw_rad, 0.5, 1e-5);  // 1 s at 0.5 rad/s
  EXPECT_NEAR(t.gyro_z_radps, 0.5, 1e-7);
}

// In the full loop: a command stream that stops without a stop command.
TEST(FirmwareInTheLoop, CommandStreamStoppingStopsTheRobot) {
  const World room = testing::square_room(3.0);
  std::vector<MotorCommand> drive = constant_script(0.3, 0.0, 2.0, 20.0);
  drive.pop_back();  // no final stop: the stream just ends at 1.95 s
  CommandList commands(drive);
  SimOptions o;
  o.lidar.enabled = false;
  Simulation sim(room, o, commands);
  sim.run_until(2000000);
  const double x_at_2s = sim.true_pose().x;
  EXPECT_GT(x_at_2s, 0.4);  // it was driving
  sim.run_until(3500000);   // watchdog at 2.45 s, then the wheels spin down (tau 0.1 s)
  const Pose2 stopped = sim.true_pose();
  sim.run_until(6000000);
  EXPECT_NEAR(sim.true_pose().x, stopped.x, 1e-4);
  EXPECT_EQ(sim.stats().firmware.watchdog_stops, 1u);
  EXPECT_LT(stopped.x - x_at_2s, 0.3 * 0.45 + 0.05);  // coasted only until the watchdog + lag
}

TEST(FirmwareInTheLoop, NanCommandsLeaveTheRobotStill) {
  const World room = testing::square_room(3.0);
  CommandList commands(constant_script(std::nan(""), 0.0, 2.0, 20.0));
  SimOptions o;
  o.lidar.enabled = false;
  Simulation sim(room, o, commands);
  sim.run_until(3000000);
  EXPECT_EQ(sim.true_pose().x, 0.0);
  EXPECT_EQ(sim.true_pose().y, 0.0);
  EXPECT_EQ(sim.stats().firmware.commands_rejected, 40u);
  EXPECT_EQ(sim.stats().firmware.commands_accepted, 1u);  // the script's final stop command
}

TEST(FirmwareInTheLoop, OpenLoopDutiesGiveTheMotorsSteadyStateSpeed) {
  const World room = testing::square_room(5.0);
  std::vector<MotorCommand> duty;
  for (int k = 0; k < 40; ++k) duty.push_back(MotorCommand::wheel_duties(k * 50000, 0.5, 0.5));
  CommandList commands(duty);
  SimOptions o;
  o.lidar.enabled = false;
  o.motors.noise_fraction = 0.0;
  o.start_pose = {-3.0, 0.0, 0.0};
  Simulation sim(room, o, commands);
  struct Wheels : SimObserver {
    WheelTruth last;
    void on_firmware_tick(const FirmwareTick&, const WheelTruth& w) override { last = w; }
  } wheels;
  sim.add_observer(wheels);
  sim.run_until(1900000);
  // Steady state of the report's fits at duty 0.5 (no feedback in duty mode), in the fits' units
  // (angular speed x nominal radius), whatever the true tyre radius.
  EXPECT_NEAR(wheels.last.left_motor_mps, 0.9977 * 0.5 - 0.07, 1e-4);
  EXPECT_NEAR(wheels.last.right_motor_mps, 0.97 * 0.5 - 0.0633, 1e-4);
}

TEST(FirmwareInTheLoop, WheelSpeedCommandsAreTracked) {
  const World room = testing::square_room(5.0);
  std::vector<MotorCommand> speeds;
  for (int k = 0; k < 40; ++k) speeds.push_back(MotorCommand::wheel_speeds(k * 50000, 0.2, 0.4));
  CommandList commands(speeds);
  SimOptions o;
  o.lidar.enabled = false;
  o.start_pose = {-3.0, 0.0, 0.0};
  Simulation sim(room, o, commands);
  struct Wheels : SimObserver {
    double left = 0.0;
    double right = 0.0;
    int n = 0;
    void on_firmware_tick(const FirmwareTick& t, const WheelTruth& w) override {
      if (t.utime < 1000000) return;
      left += w.left_rim_mps;
      right += w.right_rim_mps;
      ++n;
    }
  } wheels;
  sim.add_observer(wheels);
  sim.run_until(1990000);
  ASSERT_GT(wheels.n, 0);
  EXPECT_NEAR(wheels.left / wheels.n, 0.2, 0.02);
  EXPECT_NEAR(wheels.right / wheels.n, 0.4, 0.04);
}

TEST(FirmwareInTheLoop, WheelSpeedLoopTracksTheSetpoint) {
  const World room = testing::square_room(5.0);
  CommandList commands(constant_script(0.3, 0.0, 3.0, 20.0));
  SimOptions o;
  o.lidar.enabled = false;
  o.start_pose = {-3.0, 0.0, 0.0};
  Simulation sim(room, o, commands);
  sim.run_until(2000000);
  const double x0 = sim.true_pose().x;
  sim.run_until(3000000);
  EXPECT_NEAR(sim.true_pose().x - x0, 0.3, 0.03);  // within 10% over the last second
}

}  // namespace
}  // namespace botlab::sim
