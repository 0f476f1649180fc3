// Full SLAM on simulated runs: the issue's "simulated runs on the obstacle_slam world with
// realistic noise: full SLAM RMS at most 0.03 m" (botlab/slam/README.md, "Simulated runs").
//
// The simulator drives the loop of obstacle_slam_loop.txt around both boxes of
// obstacle_slam_10mx10m_5cm (the RTR controller on the true pose, realistic noise) for 50 s; slam runs on the log with the grid-world settings
// (botlab/slam/world_model.hpp: the automatic boundary margin and the observed-faces field) and
// heading noise while translating (--rot-var-per-trans2 0.01: the simulated gyro's bias is
// never learned, the robot never stands still). Accuracy is read on the lag-corrected clock:
// in a simulated log every utime is simulated time and the fitted lag is 0, so that is the
// robot clock itself (log-time and lidar-offset add the scan's 0.1 s between its first ray,
// which SLAM_POSE is stamped with, and its delivery).
#include <cmath>

#include <gtest/gtest.h>

#include "botlab/messages/log_file.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/rtr_source.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/waypoints_file.hpp"
#include "sim/lib/world.hpp"
#include "sim/node/message_observer.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

std::string simulate_obstacle_loop(uint64_t seed, double duration_s) {
  const sim::World world = sim::World::from_map_file(botlab_data("maps/obstacle_slam_10mx10m_5cm.map").string());
  sim::SimOptions options;
  sim::apply_noise_preset(sim::NoisePreset::kRealistic, options);
  options.seed = seed;
  sim::RtrSourceOptions rtr;
  rtr.pose_source = sim::RtrPoseSource::kTruePose;
  sim::RtrCommandSource commands(
      sim::read_waypoints_file((source_dir() / "tests/integration/slam/obstacle_slam_loop.txt").string()), rtr);
  sim::Simulation simulation(world, options, commands);
  const std::string path = (scratch_dir("slam_sim") / ("obstacle_loop_" + std::to_string(seed) + ".log")).string();
  {
    LogWriter writer(path);
    sim::MessageObserver log_out(sim::log_publisher(writer));
    simulation.add_observer(log_out);
    simulation.add_observer(commands);
    simulation.run_until(seconds_to_us(duration_s));
    EXPECT_EQ(simulation.stats().collisions, 0u);
  }
  return path;
}

double robot_clock_rms(const nlohmann::json& report) {
  EXPECT_NEAR(report.at("truth_reference").at("constant_lag").at("lag_s").get<double>(), 0.0, 0.005);
  return rms(report, "lag-corrected", "slam");
}

TEST(SlamSimulated, FullSlamOnObstacleSlamMeetsTheTargetWithTheGridWorldSettings) {
  BOTLAB_REQUIRE_SHARED_DATA();
  for (const uint64_t seed : {1u, 2u}) {
    const std::string log = simulate_obstacle_loop(seed, 50.0);
    const nlohmann::json grid = run_slam(
        {"--log", log, "--boundary-margin", "auto", "--likelihood-field", "faces", "--rot-var-per-trans2", "0.01"});
    const nlohmann::json botlab = run_slam({"--log", log});
    EXPECT_EQ(grid.at("scans").at("processed").get<int>(), grid.at("scans").at("received").get<int>());
    // Measured over seeds 1-5: 2.6-2.9 mm with the grid-world settings, 25-39 mm with BotLab's
    // (whose map and trajectory settle half a cell off the truth).
    const double grid_rms = robot_clock_rms(grid), botlab_rms = robot_clock_rms(botlab);
    EXPECT_LT(grid_rms, 0.01) << "seed " << seed;
    EXPECT_LT(3.0 * grid_rms, botlab_rms) << "seed " << seed;
  }
}

// --ray-timing auto (the default) keeps the simulator's per-ray times (ray k at k/3000 s) and
// spreads the 2017 logs' (1 us apart) over the scan period once their 5 Hz rate is known: the
// simulated run is the explicit choice's, pose for pose; on the 2017 log the first four scans keep
// their logged times (processed at once, not held back for the rate), every later one is spread,
// and the final pose is the explicit spread run's within a centimetre and not the logged run's.
TEST(SlamSimulated, RayTimingAutoUsesLoggedTimesOnSimulatedLogsAndSpreadsThe2017Ones) {
  BOTLAB_REQUIRE_SHARED_DATA();
  auto final_pose = [](const std::vector<std::string>& args) { return run_slam(args).at("final_pose"); };
  const std::string simulated = simulate_obstacle_loop(3, 20.0);
  EXPECT_EQ(final_pose({"--log", simulated}), final_pose({"--log", simulated, "--ray-timing", "logged"}));
  EXPECT_NE(final_pose({"--log", simulated}), final_pose({"--log", simulated, "--ray-timing", "spread"}));
  const std::string real = real_log("sweep_drive_square_10mx10m_5cm");
  const nlohmann::json automatic = run_slam({"--log", real});
  const nlohmann::json& timing = automatic.at("ray_timing");
  EXPECT_EQ(timing.at("scans_logged_rate_unknown").get<int>(), 4);
  EXPECT_EQ(timing.at("scans_spread").get<int>(), automatic.at("scans").at("received").get<int>() - 4);
  const nlohmann::json spread = final_pose({"--log", real, "--ray-timing", "spread"});
  const nlohmann::json& pose = automatic.at("final_pose");
  const double dx = pose[0].get<double>() - spread[0].get<double>();
  const double dy = pose[1].get<double>() - spread[1].get<double>();
  EXPECT_LT(std::hypot(dx, dy), 0.01);
  EXPECT_NE(pose, final_pose({"--log", real, "--ray-timing", "logged"}));
}

}  // namespace
}  // namespace botlab::test
