// botlab twin drives a 1 m square in the shipped room with the robot's own configuration
// (data/robot/robot.toml: mbot_bridge, rplidar_driver, slam, motion_controller), over the
// emulated board's USB data port and the emulated RPLidar's serial line, and maps it.
// Bounds are what the twin achieves with margin (measured with the emulation keeping up: map
// agreement 96.8-97.0%, SLAM_POSE rms 10-28 mm / 0.012-0.018 rad, max <= 54 mm, odometry rms
// 82-86 mm, lidar 10.0 Hz; sim/twin/README.md).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;

TEST(TwinRoomSquare, DrivesTheSquareOverTheEmulatedLinksAndMapsTheRoom) {
  const fs::path out = fs::temp_directory_path() / ("botlab_twin_test_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string src = BOTLAB_SOURCE_DIR;
  const auto r = botlab::test::run_command(
      BOTLAB_EXE, "twin --world " + src + "/data/worlds/room_boxes_5mx4m_5cm.map --config " + src +
                      "/data/robot/robot.toml --square 1.0 --duration 55 --quiet --out " + out.string());
  if (r.exit_code == 77) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "report.json");
  ASSERT_TRUE(in) << r.output;
  const nlohmann::json report = nlohmann::json::parse(in);
  SCOPED_TRACE(report.dump(2));

  // Every program ran once, from start to the end (no restarts), and the links carried data.
  for (const auto& p : report["programs"]) {
    EXPECT_EQ(p["starts"].get<int>(), 1) << p["name"];
    EXPECT_EQ(p["state"].get<std::string>(), "stopped") << p["name"];
  }
  EXPECT_TRUE(report["board_time_synced"].get<bool>());
  EXPECT_NEAR(report["lidar"]["scan_rate_hz"].get<double>(), 10.0, 0.3);
  EXPECT_GT(report["odometry_vs_truth"]["compared"].get<int>(), 2000);

  // It drove the square (4 m and back to the start corner) ...
  EXPECT_GT(report["driven_m"].get<double>(), 3.6);
  EXPECT_LT(report["final_distance_to_start_m"].get<double>(), 0.15);
  // ... SLAM followed the truth and the map it made is the room. When the machine stalled the
  // emulation for more than 0.5 s while the robot moved (timing_ok false: the board's clock jumps
  // at the next time sync), the bounds are those of such runs (measured 4.3 cm / 0.083 rad rms,
  // 92.2% agreement with 5.6 s slipped), and the test says so.
  const bool timing_ok = report["timing_ok"].get<bool>();
  if (!timing_ok) {
    std::printf("note: the emulation slipped %.1f s while the robot moved (a loaded machine): degraded bounds\n",
                report["board_slipped_while_moving_s"].get<double>());
  }
  const auto& slam = report["slam_pose_vs_truth"];
  EXPECT_GT(slam["compared"].get<int>(), 300);
  EXPECT_LT(slam["rms_position_m"].get<double>(), timing_ok ? 0.05 : 0.10);
  EXPECT_LT(slam["max_position_m"].get<double>(), timing_ok ? 0.15 : 0.30);
  EXPECT_LT(slam["rms_heading_rad"].get<double>(), timing_ok ? 0.05 : 0.15);
  EXPECT_GT(report["map"]["vs_world"]["agreement"].get<double>(), timing_ok ? 0.93 : 0.88);
  EXPECT_GT(report["map"]["world_free_known_fraction"].get<double>(), 0.85);
  EXPECT_TRUE(fs::exists(out / "map.png"));
  EXPECT_GT(fs::file_size(out / "twin.log"), 1'000'000u);
  fs::remove_all(out);
}
