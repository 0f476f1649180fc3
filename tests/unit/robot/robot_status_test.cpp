// The status line: rates over the period, SLAM's lag matched by utime, the exploration state.
#include <gtest/gtest.h>

#include "botlab/robot/robot_status.hpp"

namespace rb = botlab::robot;

TEST(RobotStatus, RatesLagAndStateOverOnePeriod) {
  rb::RobotStatus s;
  // 2 s: ODOMETRY at 100 Hz, LIDAR at 10 Hz, each scan's SLAM_POSE 20 ms after it (one lost).
  for (int i = 0; i < 200; ++i) s.on_message("ODOMETRY", 0.005 * i);
  for (int i = 0; i < 20; ++i) {
    const double t = 0.1 * i;
    s.on_message("LIDAR", t);
    s.on_lidar(1000 + i, 200, t);
    if (i == 7) continue;
    s.on_message("SLAM_POSE", t + 0.02);
    s.on_slam_pose(1000 + i, t + 0.02);
  }
  s.on_slam_pose(999999, 1.5);  // no such scan: ignored
  s.on_exploration_state("exploring");
  const std::string line = s.take_line(2.0, 12.0, {4, 5, 1});
  EXPECT_NE(line.find("botlab robot 12.0 s"), std::string::npos) << line;
  EXPECT_NE(line.find("odom 100 Hz"), std::string::npos) << line;
  EXPECT_NE(line.find("lidar 10.0 Hz 200 rays"), std::string::npos) << line;
  EXPECT_NE(line.find("slam 9.5 Hz lag 20 ms"), std::string::npos) << line;
  EXPECT_NE(line.find("explore: exploring"), std::string::npos) << line;
  EXPECT_NE(line.find("4/5 up, 1 restarts"), std::string::npos) << line;
  EXPECT_EQ(s.slam_lags_s().size(), 19u);
  // The next period starts empty.
  const std::string quiet = s.take_line(3.0, 13.0, {4, 5, 1});
  EXPECT_NE(quiet.find("odom 0 Hz"), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("lag -"), std::string::npos) << quiet;
  EXPECT_EQ(s.total("ODOMETRY"), 200u);
}
