// botlab-log end to end on a real log: what a user types, what they get.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "botlab/common/map_file.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

test::CommandResult run(const std::string& args) { return test::run_command(BOTLAB_LOG_EXE, args); }

std::string square_log() { return test::botlab_data("logs/sweep_drive_square_10mx10m_5cm.log").string(); }

TEST(BotlabLogCli, InfoJsonListsEveryChannel) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto r = run("info --json " + square_log());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["events"], 6703);
  EXPECT_EQ(j["channels"].size(), 13u);
  for (const auto& c : j["channels"]) {
    if (c["channel"] == "LCM_SELF_TEST") {
      EXPECT_EQ(c["type"], "unknown 0x6c636d2073656c66");
    } else {
      EXPECT_TRUE(c["type_known"].get<bool>()) << c["channel"];
    }
  }
  EXPECT_TRUE(j["problems"].empty());
}

TEST(BotlabLogCli, InfoTableNamesTypesAndRates) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto r = run("info " + square_log());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ODOMETRY               odometry_t"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown 0x6c636d2073656c66"), std::string::npos);
}

TEST(BotlabLogCli, ExportTruePoseCsv) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("cli_export");
  const auto csv = dir / "true_pose.csv";
  const auto r = run("export " + square_log() + " --channel TRUE_POSE --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "log_timestamp_us,utime,x,y,theta");
  int rows = 0;
  std::string line;
  double x = 0, y = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(ss, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 5u) << line;
    x = std::stod(f[2]);
    y = std::stod(f[3]);
  }
  EXPECT_EQ(rows, 2428);
  // The data README: TRUE_POSE ends at (-0.003, 0.030).
  EXPECT_NEAR(x, -0.003, 0.002);
  EXPECT_NEAR(y, 0.030, 0.002);
}

TEST(BotlabLogCli, ExportEveryKindTheIssueNames) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("cli_export_all");
  for (const char* channel : {"ODOMETRY", "MBOT_ENCODERS", "MBOT_IMU", "MBOT_MOTOR_COMMAND", "SLAM_POSE", "LIDAR"}) {
    const auto csv = dir / (std::string(channel) + ".csv");
    const auto r = run("export " + square_log() + " --channel " + channel + " --csv " + csv.string());
    EXPECT_EQ(r.exit_code, 0) << channel << ": " << r.output;
    EXPECT_GT(std::filesystem::file_size(csv), 1000u) << channel;
  }
}

TEST(BotlabLogCli, ExportErrorsAreClear) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("cli_export_err");
  auto r = run("export " + square_log() + " --channel NOPE --csv " + (dir / "x.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no events on channel 'NOPE'"), std::string::npos) << r.output;
  r = run("export " + square_log() + " --channel SLAM_MAP --csv " + (dir / "x.csv").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot be exported as CSV; exportable types:"), std::string::npos) << r.output;
  r = run("export /nonexistent.log --channel X --csv -");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent.log"), std::string::npos) << r.output;
}

TEST(BotlabLogCli, MapWritesTheLastSlamMapAsMapAndPng) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("cli_map");
  const auto prefix = (dir / "last").string();
  auto r = run("map " + square_log() + " -o " + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const OccupancyGrid last = read_map_file(prefix + ".map");
  EXPECT_EQ(last.width(), 200);
  EXPECT_GT(std::filesystem::file_size(prefix + ".png"), 1000u);
  // It is the log's last SLAM_MAP, cell for cell, and the line says which of how many.
  std::vector<uint8_t> last_data;
  std::size_t maps = 0;
  for (const auto& e : read_log_file(square_log())) {
    if (e.channel != "SLAM_MAP") continue;
    last_data = e.data;
    ++maps;
  }
  const auto msg = decode_message<lcmtypes::occupancy_grid_t>(last_data);
  ASSERT_TRUE(msg);
  EXPECT_EQ(last.cells(), msg->cells);
  const std::string of_all = " of " + std::to_string(maps) + " on SLAM_MAP";
  EXPECT_NE(r.output.find("map " + std::to_string(maps) + of_all), std::string::npos) << r.output;
  // An earlier map differs from the last one and is an earlier one of the same maps; none
  // exists before the first.
  r = run("map " + square_log() + " --at 3 -o " + (dir / "early").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read_map_file((dir / "early.map").string()).cells(), last.cells());
  EXPECT_NE(r.output.find(of_all), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("map " + std::to_string(maps) + of_all), std::string::npos) << r.output;
  r = run("map " + square_log() + " --at 1 -o " + (dir / "none").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no maps on channel 'SLAM_MAP' at or before 1"), std::string::npos) << r.output;
}

TEST(BotlabLogCli, CutKeepsTheWindowAndChannels) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("cli_cut");
  const auto out = (dir / "cut.log").string();
  auto r = run("cut " + square_log() + " --from 5 --to 10 --channels TRUE_POSE,LIDAR -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto all = read_log_file(square_log());
  const auto cut = read_log_file(out);
  std::size_t expected = 0;
  for (const auto& e : all) {
    const double t = (e.timestamp_us - all.front().timestamp_us) * 1e-6;
    if (t >= 5 && t <= 10 && (e.channel == "TRUE_POSE" || e.channel == "LIDAR")) ++expected;
  }
  EXPECT_EQ(cut.size(), expected);
  EXPECT_GT(expected, 400u);
  for (const auto& e : cut) EXPECT_TRUE(e.channel == "TRUE_POSE" || e.channel == "LIDAR");
  r = run("cut " + square_log() + " --from 10 --to 5 -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("before --from"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace botlab
