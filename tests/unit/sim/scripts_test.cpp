#include "sim/lib/scripts.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "botlab/common/pose2.hpp"

namespace botlab::sim {
namespace {

TEST(Scripts, SquareDrivesFourSidesAndFourQuarterTurnsThenStops) {
  const std::vector<MotorCommand> cmds = square_script({});
  ASSERT_FALSE(cmds.empty());
  // Integrate the commands as held values: 4 m of travel and 2 pi of turning.
  double distance = 0.0;
  double turn = 0.0;
  for (std::size_t i = 0; i + 1 < cmds.size(); ++i) {
    const double dt = us_to_seconds(cmds[i + 1].utime - cmds[i].utime);
    distance += cmds[i].a * dt;
    turn += cmds[i].b * dt;
  }
  EXPECT_NEAR(distance, 4.0, 1e-9);
  EXPECT_NEAR(turn, 2.0 * kPi, 1e-4);
  EXPECT_EQ(cmds.back().a, 0.0);
  EXPECT_EQ(cmds.back().b, 0.0);
  EXPECT_EQ(cmds[1].utime - cmds[0].utime, 50000);  // 20 Hz
}

TEST(Scripts, ConstantHoldsThenStops) {
  const std::vector<MotorCommand> cmds = constant_script(0.2, -0.1, 1.0, 10.0);
  ASSERT_EQ(cmds.size(), 11u);
  EXPECT_EQ(cmds[9].utime, 900000);
  EXPECT_EQ(cmds[9].a, 0.2);
  EXPECT_EQ(cmds[10].utime, 1000000);
  EXPECT_EQ(cmds[10].a, 0.0);
}

TEST(CommandList, DeliversCommandsOnceWhenTheirTimeComes) {
  CommandList list({MotorCommand::body_velocity(0, 1.0, 0.0), MotorCommand::body_velocity(100, 2.0, 0.0),
                    MotorCommand::body_velocity(100, 3.0, 0.0), MotorCommand::body_velocity(250, 4.0, 0.0)});
  std::vector<MotorCommand> got;
  list.poll(50, got);
  ASSERT_EQ(got.size(), 1u);
  list.poll(100, got);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].a, 3.0);
  list.poll(100, got);
  EXPECT_EQ(got.size(), 3u);
  list.poll(1000, got);
  EXPECT_EQ(got.size(), 4u);
  EXPECT_EQ(list.last_time_us(), 250);
}

TEST(CommandList, RejectsCommandsOutOfOrder) {
  EXPECT_THROW(CommandList({MotorCommand::body_velocity(100, 0.0, 0.0), MotorCommand::body_velocity(50, 0.0, 0.0)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace botlab::sim
