#include "sim/lib/rtr_source.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "botlab/common/input_error.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/waypoints_file.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

TEST(SquareWaypoints, FourCornersPerLapEndingAtTheStart) {
  const std::vector<Pose2> w = square_waypoints(0.5, 2);
  ASSERT_EQ(w.size(), 8u);
  EXPECT_EQ(w[0].x, 0.5);
  EXPECT_EQ(w[1].y, 0.5);
  EXPECT_EQ(w[3].x, 0.0);
  EXPECT_EQ(w[7].theta, 0.0);
  EXPECT_THROW(square_waypoints(0.0, 1), std::invalid_argument);
  EXPECT_THROW(square_waypoints(1.0, 0), std::invalid_argument);
}

TEST(RtrCommandSource, AnswersEachPoseAtTheNextTick) {
  RtrCommandSource source({{1.0, 0.0, 0.0}}, RtrSourceOptions{});
  std::vector<MotorCommand> arrived;
  source.poll(0, arrived);
  EXPECT_TRUE(arrived.empty());  // nothing before the first pose
  source.on_odometry(0, {});
  source.on_odometry(10000, {});
  source.poll(10000, arrived);
  ASSERT_EQ(arrived.size(), 2u);
  EXPECT_EQ(arrived[0].utime, 0);
  EXPECT_EQ(arrived[0].a, 0.0);  // no time has passed: the limiter holds 0
  EXPECT_EQ(arrived[1].kind, MotorCommand::Kind::kBodyVelocity);
  EXPECT_GT(arrived[1].a, 0.0);  // facing the waypoint: drive
  arrived.clear();
  source.poll(20000, arrived);
  EXPECT_TRUE(arrived.empty());  // each command once
}

TEST(RtrCommandSource, TruePoseModeUsesTheStartFrame) {
  RtrSourceOptions o;
  o.pose_source = RtrPoseSource::kTruePose;
  o.start_pose = {2.0, 1.0, kPi / 2};
  RtrCommandSource source({{1.0, 0.0, 0.0}}, o);
  source.on_odometry(0, {5.0, 5.0, 1.0});  // ignored in this mode
  source.on_true_pose({0, o.start_pose});
  source.on_true_pose({10000, o.start_pose});
  std::vector<MotorCommand> arrived;
  source.poll(10000, arrived);
  ASSERT_EQ(arrived.size(), 2u);
  EXPECT_GT(arrived[1].a, 0.0);  // at the start frame's origin, facing the waypoint
  EXPECT_NEAR(arrived[1].b, 0.0, 1e-12);
}

TEST(RtrCommandSource, DrivesTheSquareOnTheTruePose) {
  const World room = testing::square_room(2.0);
  SimOptions o;
  apply_noise_preset(NoisePreset::kIdeal, o);
  o.lidar.enabled = false;
  o.start_pose = {-0.5, -0.5, 0.0};
  RtrSourceOptions ro;
  ro.pose_source = RtrPoseSource::kTruePose;
  ro.start_pose = o.start_pose;
  RtrCommandSource source(square_waypoints(1.0, 1), ro);
  Simulation sim(room, o, source);
  sim.add_observer(source);
  struct Corners : SimObserver {
    double closest[4] = {1e9, 1e9, 1e9, 1e9};
    void on_true_pose(const StampedPose2& p) override {
      const Pose2 corners[4] = {{0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}, {-0.5, -0.5, 0}};
      for (int i = 0; i < 4; ++i) closest[i] = std::min(closest[i], distance(p.pose, corners[i]));
    }
  } corners;
  sim.add_observer(corners);
  sim.run_until(60000000);
  ASSERT_TRUE(source.done());
  for (double d : corners.closest) EXPECT_LT(d, 0.05);  // RTR's 5 cm distance threshold
  EXPECT_LT(std::abs(angle_diff(sim.true_pose().theta, 0.0)), 0.08);
  EXPECT_EQ(sim.stats().firmware.watchdog_stops, 0u);
  EXPECT_EQ(sim.stats().collisions, 0u);
}

TEST(RtrCommandSource, RejectsAnEmptyOrNonFinitePath) {
  EXPECT_THROW(RtrCommandSource({}, RtrSourceOptions{}), std::invalid_argument);
  EXPECT_THROW(RtrCommandSource({{std::nan(""), 0.0, 0.0}}, RtrSourceOptions{}), std::invalid_argument);
  RtrSourceOptions bad;
  bad.controller.kw = -1.0;
  EXPECT_THROW(RtrCommandSource({{1.0, 0.0, 0.0}}, bad), std::invalid_argument);
}

TEST(WaypointsFile, ReadsXYThetaLinesWithCommentsAndBlanks) {
  const std::vector<Pose2> w =
      parse_waypoints_text("# a rectangle\n0.3 0 1.5708\n\n  0.3 0.25 3.1416\r\n0 0.25 -1.5708 \n", "w.txt");
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[1].x, 0.3);
  EXPECT_EQ(w[1].y, 0.25);
  EXPECT_EQ(w[2].theta, -1.5708);
}

std::string error_of(const std::string& text) {
  try {
    parse_waypoints_text(text, "w.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WaypointsFile, BadLinesAreErrorsNamingFileAndLine) {
  EXPECT_NE(error_of("1 2 3\n1 2\n").find("w.txt:2:"), std::string::npos) << error_of("1 2 3\n1 2\n");
  EXPECT_NE(error_of("1 2 3 4\n").find("w.txt:1:"), std::string::npos);
  EXPECT_NE(error_of("1 2 3\n\n1 2 x\n").find("w.txt:3: theta 'x'"), std::string::npos) << error_of("1 2 3\n\n1 2 x\n");
  EXPECT_NE(error_of("nan 0 0\n").find("w.txt:1: x 'nan'"), std::string::npos);
  EXPECT_NE(error_of("1e999 0 0\n").find("w.txt:1:"), std::string::npos);
  EXPECT_NE(error_of("1,2,3\n").find("w.txt:1:"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n\n").find("no waypoint"), std::string::npos);
  EXPECT_THROW(read_waypoints_file("/nonexistent/waypoints.txt"), InputError);
}

}  // namespace
}  // namespace botlab::sim
