// botlab-sim end to end: runs the command on real BotLab maps and on the project's worlds, reads
// the logs back, and checks its handling of bad input.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <map>
#include <optional>
#include <utility>
#include <vector>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSharedData = botlab::test::shared_data_dir().string();  // honours BOTLAB_SHARED_DATA
const std::string kObstacleMap = kSharedData + "/botlab/maps/obstacle_slam_10mx10m_5cm.map";
const std::string kRealLog = kSharedData + "/botlab/logs/sweep_drive_square_10mx10m_5cm.log";
const std::string kRoom = std::string(BOTLAB_SOURCE_DIR) + "/data/worlds/room_boxes_5mx4m_5cm.map";
const std::string kCorridor = std::string(BOTLAB_SOURCE_DIR) + "/data/worlds/corridor_loop_8mx6m_5cm.map";

using Result = botlab::test::CommandResult;

Result run(const std::string& args) { return botlab::test::run_command(BOTLAB_SIM_EXE, args); }

std::string temp_path(const std::string& name) {
  return (fs::path(::testing::TempDir()) / ("botlab_sim_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Every event decodes as the type BotLab publishes on its channel; returns events per channel.
std::map<std::string, int> check_log(const std::string& path) {
  std::vector<botlab::LogProblem> problems;
  const auto events = botlab::read_log_file(path, &problems);
  EXPECT_TRUE(problems.empty()) << path;
  std::map<std::string, int> counts;
  for (const auto& e : events) {
    ++counts[e.channel];
    const auto fp = botlab::read_fingerprint(e.data);
    const botlab::MessageType* type = fp ? botlab::identify_type(*fp, e.channel) : nullptr;
    EXPECT_NE(type, nullptr) << e.channel << " has an unknown fingerprint";
    if (type == nullptr) continue;
    EXPECT_EQ(type, botlab::expected_type_for_channel(e.channel)) << e.channel;
    EXPECT_TRUE(type->decodes(e.data)) << e.channel;
  }
  return counts;
}

void expect_robot_channels(const std::map<std::string, int>& counts, double duration_s) {
  using namespace botlab::channels;
  const auto at_rate = [&](const char* channel, double hz) {
    const auto it = counts.find(channel);
    ASSERT_NE(it, counts.end()) << channel;
    EXPECT_NEAR(it->second, hz * duration_s, 2.0) << channel;
  };
  at_rate(kOdometry, 100.0);
  at_rate(kEncoders, 100.0);
  at_rate(kImu, 100.0);
  at_rate(kTruePose, 100.0);
  at_rate(kLidar, 10.0);
  // And the commands the robot received, as BotLab's robot logs hold them.
  EXPECT_GT(counts.count(kMotorCommand), 0u);
  EXPECT_EQ(counts.size(), 6u);
}

TEST(BotlabSim, HelpExitsCleanly) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "--world"));
  EXPECT_TRUE(contains(r.output, "--cmd-log"));
}

TEST(BotlabSim, ShortRunOnTheObstacleMap) {
  if (!fs::exists(kObstacleMap)) GTEST_SKIP() << "shared data not found: " << kObstacleMap;
  const std::string out = temp_path("obstacle.log");
  const Result r = run("--world " + kObstacleMap + " --duration 8 --seed 3 --script square --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_robot_channels(check_log(out), 8.0);
  fs::remove(out);
}

TEST(BotlabSim, ReplaysTheCommandsOfARealRobotLog) {
  if (!fs::exists(kRealLog) || !fs::exists(kObstacleMap)) {
    GTEST_SKIP() << "shared data not found: " << kRealLog;
  }
  const std::string out = temp_path("replay.log");
  const Result r = run("--world " + kObstacleMap + " --duration 10 --cmd-log " + kRealLog + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "commands accepted")) << r.output;
  expect_robot_channels(check_log(out), 10.0);
  fs::remove(out);
}

TEST(BotlabSim, ProjectWorldRunIsDeterministic) {
  const std::string a = temp_path("room_a.log");
  const std::string b = temp_path("room_b.log");
  const std::string c = temp_path("room_c.log");
  const std::string common = "--world " + kRoom + " --duration 6 --script square --quiet --out ";
  ASSERT_EQ(run(common + a + " --seed 11").exit_code, 0);
  ASSERT_EQ(run(common + b + " --seed 11").exit_code, 0);
  ASSERT_EQ(run(common + c + " --seed 12").exit_code, 0);
  expect_robot_channels(check_log(a), 6.0);
  const std::string bytes = slurp(a);
  EXPECT_FALSE(bytes.empty());
  EXPECT_EQ(bytes, slurp(b)) << "same seed, different log";
  EXPECT_NE(bytes, slurp(c)) << "different seed, same log";
  for (const auto& p : {a, b, c}) fs::remove(p);
}

TEST(BotlabSim, LiveLcmPublishesTheSameChannels) {
  // LCM's file:// provider in write mode stands in for a network: no traffic leaves the host.
  const std::string out = temp_path("live.log");
  const Result r = run("--world " + kRoom +
                       " --duration 3 --script square --real-time-factor 0 "
                       "--lcm-url 'file://" +
                       out + "?mode=w'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_robot_channels(check_log(out), 3.0);
  fs::remove(out);
}

TEST(BotlabSim, CommandLogAndConfigFile) {
  // A command log of our own: 0.2 m/s for 0.95 s (20 commands at 20 Hz), then nothing.
  const std::string cmds = temp_path("cmds.log");
  {
    botlab::LogWriter w(cmds);
    for (int i = 0; i < 20; ++i) {
      lcmtypes::mbot_motor_command_t c{};
      c.utime = i;
      c.trans_v = 0.2f;
      w.write_message(5000000 + i * 50000, botlab::channels::kMotorCommand, c);
    }
  }
  const std::string config = temp_path("sim.toml");
  std::ofstream(config) << "world = \"" << kCorridor << "\"\nstart = [0.0, -2.5, 0.0]\n"
                        << "duration = 3\nlidar-rays = 100\nseed = 5\n";
  const std::string out = temp_path("corridor.log");
  const Result r = run("--config " + config + " --cmd-log " + cmds + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "commands accepted 20")) << r.output;
  EXPECT_TRUE(contains(r.output, "watchdog stops 1")) << r.output;
  const auto events = botlab::read_log_file(out);
  float last_x = 0.0f;
  for (const auto& e : events) {
    if (e.channel != botlab::channels::kTruePose) continue;
    const auto pose = botlab::decode_message<lcmtypes::pose_xyt_t>(e.data);
    ASSERT_TRUE(pose.has_value());
    last_x = pose->x;
  }
  // Driven until the watchdog stopped it 0.5 s after the last command: 1.45 s at 0.2 m/s.
  EXPECT_NEAR(last_x, 0.2 * 1.45, 0.04);
  for (const auto& p : {cmds, config, out}) fs::remove(p);
}

// The TRUE_POSE events of a log, as (timestamp, encoded bytes).
std::vector<std::pair<int64_t, std::vector<uint8_t>>> true_poses(const std::string& path) {
  std::vector<std::pair<int64_t, std::vector<uint8_t>>> out;
  for (const auto& e : botlab::read_log_file(path)) {
    if (e.channel == botlab::channels::kTruePose) out.emplace_back(e.timestamp_us, e.data);
  }
  return out;
}

TEST(BotlabSim, ReplayingASimulatedLogsCommandsReproducesItsTruePose) {
  // Closed loop: the RTR controller's commands depend on the odometry, so they are irregular
  // in value; the log holds them as received, and replaying them (same seed) drives the same.
  const std::string recorded = temp_path("rtr_recorded.log");
  const std::string replayed = temp_path("rtr_replayed.log");
  const std::string common = "--world " + kRoom + " --duration 20 --seed 4 --no-lidar --quiet ";
  ASSERT_EQ(run(common + "--rtr-square 0.6 --out " + recorded).exit_code, 0);
  ASSERT_EQ(run(common + "--cmd-log " + recorded + " --out " + replayed).exit_code, 0);
  const auto a = true_poses(recorded);
  const auto b = true_poses(replayed);
  ASSERT_EQ(a.size(), 2001u);
  EXPECT_TRUE(a == b) << "replayed commands drove another path";
  const auto last = botlab::decode_message<lcmtypes::pose_xyt_t>(a.back().second);
  ASSERT_TRUE(last.has_value());
  EXPECT_GT(std::hypot(last->x, last->y), 0.1);  // it did drive (not back at the start yet)
  for (const auto& p : {recorded, replayed}) fs::remove(p);
}

TEST(BotlabSim, RtrSquareOnOdometryClosesInTheOdometryFrame) {
  const std::string out = temp_path("rtr_square.log");
  const Result r = run("--world " + kRoom +
                       " --duration 45 --seed 2 --rtr-square 1 --laps 1 "
                       "--no-lidar --out " +
                       out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "RTR path of 4 waypoints done at")) << r.output;
  EXPECT_TRUE(contains(r.output, "watchdog stops 0")) << r.output;
  fs::remove(out);
}

TEST(BotlabSim, BadWaypointsFileNamesFileAndLine) {
  const std::string path = temp_path("waypoints.txt");
  std::ofstream(path) << "# x y theta\n0.5 0 1.57\n0.5 0.5\n";
  const Result r = run("--world " + kRoom + " --duration 5 --rtr-waypoints " + path + " --out " + temp_path("x.log"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.output, path + ":3:")) << r.output;
  const Result both =
      run("--world " + kRoom + " --duration 5 --rtr-waypoints " + path + " --rtr-square 1 --out " + temp_path("x.log"));
  EXPECT_NE(both.exit_code, 0);  // one command source only
  fs::remove(path);
}

TEST(BotlabSim, IdealNoiseKeepsOdometryOnTheTruthAndExplicitOptionsWin) {
  const std::string out = temp_path("ideal.log");
  const Result r = run("--world " + kRoom +
                       " --duration 26 --script square --noise ideal "
                       "--no-lidar --out " +
                       out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto events = botlab::read_log_file(out);
  std::optional<lcmtypes::odometry_t> odometry;
  std::optional<lcmtypes::pose_xyt_t> truth;
  for (const auto& e : events) {
    if (e.channel == botlab::channels::kOdometry) {
      odometry = botlab::decode_message<lcmtypes::odometry_t>(e.data);
    } else if (e.channel == botlab::channels::kTruePose) {
      truth = botlab::decode_message<lcmtypes::pose_xyt_t>(e.data);
    }
  }
  ASSERT_TRUE(odometry && truth);
  EXPECT_NEAR(odometry->x, truth->x, 5e-4);  // start (0, 0, 0): the frames coincide
  EXPECT_NEAR(odometry->y, truth->y, 5e-4);
  // An explicit option overrides the preset: a 2% larger left tyre turns the robot right.
  const Result big = run("--world " + kRoom +
                         " --duration 26 --script square --noise ideal "
                         "--left-wheel-radius-m 0.0427 --no-lidar --out " +
                         out);
  ASSERT_EQ(big.exit_code, 0) << big.output;
  float final_truth_theta = 0.0f;
  float final_odometry_theta = 0.0f;
  for (const auto& e : botlab::read_log_file(out)) {
    if (e.channel == botlab::channels::kTruePose) {
      final_truth_theta = botlab::decode_message<lcmtypes::pose_xyt_t>(e.data)->theta;
    } else if (e.channel == botlab::channels::kOdometry) {
      final_odometry_theta = botlab::decode_message<lcmtypes::odometry_t>(e.data)->theta;
    }
  }
  EXPECT_GT(std::abs(final_truth_theta - final_odometry_theta), 0.2);
  fs::remove(out);
}

TEST(BotlabSim, ConfigFileWithAnUnknownKeyIsRejected) {
  const std::string config = temp_path("bad.toml");
  std::ofstream(config) << "world = \"" << kRoom << "\"\nduration = 1\nlidar-rayz = 100\n";
  const Result r = run("--config " + config + " --script square --out " + temp_path("x.log"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "lidar-rayz")) << r.output;
  fs::remove(config);
}

TEST(BotlabSim, MissingOrMalformedWorldIsAnError) {
  const Result missing = run("--world /nonexistent.map --duration 1 --script square --out " + temp_path("x.log"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_TRUE(contains(missing.output, "/nonexistent.map")) << missing.output;

  const std::string bad = temp_path("bad.map");
  std::ofstream(bad) << "0 0 2 2 0.05\n0 0\n0 zero\n";
  const Result malformed = run("--world " + bad + " --duration 1 --script square --out " + temp_path("x.log"));
  EXPECT_EQ(malformed.exit_code, 1);
  EXPECT_TRUE(contains(malformed.output, bad + ":3:")) << malformed.output;
  fs::remove(bad);
}

TEST(BotlabSim, StartPoseInAWallIsAnError) {
  const Result r =
      run("--world " + kRoom + " --start 2.45,0,0 --duration 1 --script square --out " + temp_path("x.log"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.output, "inside a wall")) << r.output;
}

TEST(BotlabSim, NanCommandsAreIgnoredAndCounted) {
  const std::string out = temp_path("nan.log");
  const Result r = run("--world " + kRoom + " --duration 2 --constant nan,0 --no-lidar --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "ignored (non-finite or absurd) 40")) << r.output;
  EXPECT_TRUE(contains(r.output, "final true pose (0.000, 0.000, 0.000)")) << r.output;
  fs::remove(out);
}

TEST(BotlabSim, GeneratorReproducesTheCommittedWorlds) {
  const fs::path dir = fs::path(::testing::TempDir()) / "botlab_sim_worlds";
  fs::create_directories(dir);
  const std::string cmd = std::string(BOTLAB_SIM_WORLDS_EXE) + " --out-dir " + dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const auto& name : {"room_boxes_5mx4m_5cm.map", "corridor_loop_8mx6m_5cm.map", "open_arena_12mx12m_5cm.map"}) {
    EXPECT_EQ(slurp((dir / name).string()), slurp(std::string(BOTLAB_SOURCE_DIR) + "/data/worlds/" + name)) << name;
  }
  fs::remove_all(dir);
}

}  // namespace
