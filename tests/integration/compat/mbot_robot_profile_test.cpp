// `botlab robot` with the stock-MBot configuration (data/robot/mbot.toml: mbot_compat, slam with
// the counter-clockwise lidar, motion_controller, and here lcm-logger) against a stand-in for a
// stock current MBot: a log of only the current set's messages (a simulator run made into one)
// played onto the robot's LCM (tcpq:// through a hub on 127.0.0.1) by LCM's lcm-logplayer. Our
// SLAM must localize on it, and the stop must reach the robot in its own message set.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "child_process.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"
#include "stock_log.hpp"

namespace botlab {
namespace {

namespace fs = std::filesystem;

TEST(MbotRobotOnStockMessages, BotlabRobotLocalizesOnAStockMbotsMessagesAndStopsItInItsOwnSet) {
  const fs::path hub_script = test::source_dir() / "tests/pil/harness/twin/hub.mjs";
  if (test::run_command("node", "--version").exit_code != 0 || !fs::exists(hub_script))
    GTEST_SKIP() << "node (for the tcpq hub on 127.0.0.1, " << hub_script << ") is not available";
  if (test::run_command("sh", "-c 'command -v lcm-logger && command -v lcm-logplayer'").exit_code != 0)
    GTEST_SKIP() << "lcm-logger / lcm-logplayer are not installed";
  const fs::path dir = test::scratch_dir("mbot_robot_profile");
  // The stand-in robot's log: a 12 s square, in the current set only, without commands.
  const std::string world = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
  const std::string sim = (dir / "sim.log").string(), both = (dir / "both.log").string(),
                    stock = (dir / "stock.log").string();
  ASSERT_EQ(test::run_command(
                BOTLAB_SIM_EXE,
                "--world '" + world + "' --start 0,0,0 --duration 12 --seed 5 --script square --out '" + sim + "'")
                .exit_code,
            0);
  ASSERT_EQ(test::run_command(BOTLAB_COMPAT_EXE, "--log '" + sim + "' --to mbot --out '" + both + "'").exit_code, 0);
  test::write_stock_log(both, stock, false);

  test::Child hub({"node", hub_script.string()}, dir / "hub.out", true);
  const auto url = hub.wait_for(std::regex(R"(lcm (tcpq://127\.0\.0\.1:\d+))"), 20.0);
  ASSERT_TRUE(url) << hub.output();
  // data/robot/mbot.toml with this hub's URL, a scratch log folder and the logger on.
  std::ifstream profile(test::source_dir() / "data/robot/mbot.toml");
  std::string config((std::istreambuf_iterator<char>(profile)), std::istreambuf_iterator<char>());
  config = std::regex_replace(config, std::regex(R"(\[logger\]\nenabled = false)"), "[logger]\nenabled = true");
  config = std::regex_replace(config, std::regex("num-particles = 300"), "num-particles = 200, grid-world = true");
  const fs::path config_path = dir / "mbot.toml";
  std::ofstream(config_path) << config;
  const fs::path logs = dir / "robot-logs";
  test::Child robot({BOTLAB_ROBOT_EXE, "robot", "--config", config_path.string(), "--lcm-url", *url, "--log-dir",
                     logs.string(), "--duration", "40"},
                    dir / "robot.out");
  ASSERT_TRUE(robot.wait_for(std::regex(R"(4/4 up)"), 30.0)) << robot.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // the programs' subscriptions
  const auto played = test::run_command("lcm-logplayer", "--lcm-url=" + *url + " --speed=2 '" + stock + "'");
  EXPECT_EQ(played.exit_code, 0) << played.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the last scans through slam
  EXPECT_TRUE(WIFEXITED(robot.stop(SIGINT))) << robot.output();
  hub.stop(SIGTERM);
  const std::string out = robot.output();

  // What the robot's LCM carried, as the logger recorded it.
  std::string recording;
  for (const auto& entry : fs::directory_iterator(logs)) {
    if (entry.path().filename().string().rfind("robot.lcmlog", 0) == 0) recording = entry.path().string();
  }
  ASSERT_FALSE(recording.empty()) << out;
  const std::vector<LogEvent> rec = read_log_file(recording);
  const uint64_t pose_fp = static_cast<uint64_t>(lcmtypes::pose_xyt_t::getHash());
  std::vector<lcmtypes::pose_xyt_t> slam, truth;
  int odometry = 0, mbot_odometry = 0;
  std::vector<mbot_lcm_msgs::twist2D_t> commands;
  for (const LogEvent& e : rec) {
    if (read_fingerprint(e.data) == pose_fp) {
      const auto p = decode_message<lcmtypes::pose_xyt_t>(e.data);
      if (!p) continue;
      if (e.channel == "SLAM_POSE") slam.push_back(*p);
      if (e.channel == "TRUE_POSE") truth.push_back(*p);
      odometry += e.channel == "ODOMETRY";
      mbot_odometry += e.channel == "MBOT_ODOMETRY";
    }
    if (e.channel == "MBOT_VEL_CMD") {
      if (const auto t = decode_message<mbot_lcm_msgs::twist2D_t>(e.data)) commands.push_back(*t);
    }
  }
  std::printf("recorded %zu events: %d MBOT_ODOMETRY -> %d ODOMETRY, %zu SLAM_POSE, %zu MBOT_VEL_CMD\n", rec.size(),
              mbot_odometry, odometry, slam.size(), commands.size());
  EXPECT_GT(mbot_odometry, 1000);
  EXPECT_EQ(odometry, mbot_odometry) << "every stock odometry message translated once";
  ASSERT_GT(slam.size(), 50u) << out;
  // The last SLAM pose against the truth at its time (both on the simulator's clock).
  const lcmtypes::pose_xyt_t& last = slam.back();
  const lcmtypes::pose_xyt_t* at = nullptr;
  for (const auto& t : truth) {
    if (t.utime <= last.utime) at = &t;
  }
  ASSERT_NE(at, nullptr);
  const double error_m = std::hypot(last.x - at->x, last.y - at->y);
  std::printf("last SLAM_POSE (%.3f, %.3f) vs truth (%.3f, %.3f): %.4f m\n", last.x, last.y, at->x, at->y, error_m);
  EXPECT_LT(error_m, 0.05);
  // botlab robot's zero MBOT_MOTOR_COMMAND on stopping reached the robot as MBOT_VEL_CMD.
  ASSERT_FALSE(commands.empty()) << out;
  EXPECT_EQ(commands.back().vx, 0.0f);
  EXPECT_EQ(commands.back().wz, 0.0f);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace botlab
