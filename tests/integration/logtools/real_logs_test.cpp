// The three real BotLab logs: read exactly as LCM reads them, every channel's type recognised,
// byte-exact rewrite, and the damage policy on real bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include <lcm/lcm-cpp.hpp>

#include "botlab/logtools/log_summary.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/messages/typed_message.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

using Bytes = std::vector<uint8_t>;

const char* const kLogs[] = {"sweep_drive_square_10mx10m_5cm.log", "sweep_convex_10mx10m_5cm.log",
                             "mapping_convex_10mx10m_5cm_offcenter.log"};

std::string log_path(const char* name) { return test::botlab_data(std::string("logs/") + name).string(); }

Bytes read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

TEST(RealLogs, ReaderAgreesWithLcmLogFile) {
  BOTLAB_REQUIRE_SHARED_DATA();
  for (const char* name : kLogs) {
    SCOPED_TRACE(name);
    std::vector<LogProblem> problems;
    const auto ours = read_log_file(log_path(name), &problems);
    EXPECT_TRUE(problems.empty());
    lcm::LogFile lcm_log(log_path(name), "r");
    ASSERT_TRUE(lcm_log.good());
    std::size_t i = 0;
    while (const lcm::LogEvent* e = lcm_log.readNextEvent()) {
      ASSERT_LT(i, ours.size());
      EXPECT_EQ(ours[i].event_number, e->eventnum);
      EXPECT_EQ(ours[i].timestamp_us, e->timestamp);
      EXPECT_EQ(ours[i].channel, e->channel);
      ASSERT_EQ(ours[i].data.size(), static_cast<std::size_t>(e->datalen));
      EXPECT_EQ(0, std::memcmp(ours[i].data.data(), e->data, ours[i].data.size()));
      ++i;
    }
    EXPECT_EQ(i, ours.size());
  }
}

TEST(RealLogs, RewriteIsByteExact) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto out = test::scratch_dir("real_rewrite") / "copy.log";
  for (const char* name : kLogs) {
    SCOPED_TRACE(name);
    {
      LogWriter writer(out.string());
      for (const auto& e : read_log_file(log_path(name))) writer.write(e);
    }
    EXPECT_TRUE(read_bytes(out.string()) == read_bytes(log_path(name)));
  }
}

TEST(RealLogs, EveryChannelTypeIsRecognisedExceptLcmInternals) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::map<std::string, std::string> expected = {{"LIDAR", "lidar_t"},
                                                       {"ODOMETRY", "odometry_t"},
                                                       {"MBOT_ENCODERS", "mbot_encoder_t"},
                                                       {"MBOT_IMU", "mbot_imu_t"},
                                                       {"MBOT_MOTOR_COMMAND", "mbot_motor_command_t"},
                                                       {"MBOT_TIMESYNC", "timestamp_t"},
                                                       {"TRUE_POSE", "pose_xyt_t"},
                                                       {"SLAM_POSE", "pose_xyt_t"},
                                                       {"SLAM_MAP", "occupancy_grid_t"},
                                                       {"SLAM_PARTICLES", "particles_t"},
                                                       {"CONTROLLER_PATH", "robot_path_t"},
                                                       {"PATH_RECIEVED", "message_received_t"}};
  for (const char* name : kLogs) {
    SCOPED_TRACE(name);
    const LogSummary s = summarize_log(log_path(name));
    EXPECT_TRUE(s.problems.empty());
    for (const auto& c : s.channels) {
      SCOPED_TRACE(c.channel);
      if (c.channel == "LCM_SELF_TEST" || c.channel == "LCM_TUNNEL_INTROSPECT") {
        EXPECT_FALSE(c.type_known);
        EXPECT_EQ(c.type.rfind("unknown 0x", 0), 0u);
        continue;
      }
      EXPECT_TRUE(c.type_known);
      ASSERT_TRUE(expected.count(c.channel));
      EXPECT_EQ(c.type, expected.at(c.channel));
      EXPECT_EQ(c.decode_failures, 0u);
    }
  }
}

TEST(RealLogs, EveryEventOfAKnownTypeDecodesIntoItsTypedMessage) {
  BOTLAB_REQUIRE_SHARED_DATA();
  for (const char* name : kLogs) {
    SCOPED_TRACE(name);
    std::map<std::string, std::size_t> unknown;
    std::size_t lidar_rays = 0, odometry = 0;
    for (const auto& e : read_log_file(log_path(name))) {
      const TypedMessage msg = decode_typed(e);
      if (std::holds_alternative<std::monostate>(msg)) ++unknown[e.channel];
      if (const auto* scan = std::get_if<lcmtypes::lidar_t>(&msg)) lidar_rays += scan->ranges.size();
      if (e.channel == "ODOMETRY") odometry += std::holds_alternative<lcmtypes::odometry_t>(msg);
    }
    for (const auto& [channel, count] : unknown) {
      EXPECT_TRUE(channel == "LCM_SELF_TEST" || channel == "LCM_TUNNEL_INTROSPECT") << channel;
    }
    EXPECT_GT(lidar_rays, 100u * 200u);
    EXPECT_GT(odometry, 900u);
  }
}

TEST(RealLogs, ClockOffsetsShowTheTwoClocks) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const LogSummary s = summarize_log(log_path("sweep_drive_square_10mx10m_5cm.log"));
  std::map<std::string, const ChannelSummary*> by_channel;
  for (const auto& c : s.channels) by_channel[c.channel] = &c;
  // TRUE_POSE is stamped on the logging laptop; the robot's clock runs 0.16-0.19 s behind.
  EXPECT_NEAR(*by_channel.at("TRUE_POSE")->median_clock_offset_s, 0.0, 0.005);
  EXPECT_GT(*by_channel.at("ODOMETRY")->median_clock_offset_s, 0.12);
  EXPECT_LT(*by_channel.at("ODOMETRY")->median_clock_offset_s, 0.20);
  EXPECT_EQ(by_channel.at("LIDAR")->count, 125u);
  EXPECT_NEAR(by_channel.at("LIDAR")->rate_hz(), 5.0, 0.1);
  EXPECT_NEAR(by_channel.at("TRUE_POSE")->rate_hz(), 98.0, 1.0);
}

TEST(RealLogs, TruncatedRealLogKeepsEveryCompleteEvent) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string src = log_path("sweep_drive_square_10mx10m_5cm.log");
  const auto all = read_log_file(src);
  const Bytes bytes = read_bytes(src);
  // Cut in the middle of event 3000's data.
  const uint64_t cut_at = all[3000].file_offset + 40;
  const auto path = test::scratch_dir("real_trunc") / "cut.log";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(cut_at));
  }
  std::vector<LogProblem> problems;
  const auto events = read_log_file(path.string(), &problems);
  EXPECT_EQ(events.size(), 3000u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, LogProblem::Kind::kTruncated);
  EXPECT_EQ(problems[0].offset, all[3000].file_offset);
}

TEST(RealLogs, CorruptBytesInARealLogLoseOnlyTheDamagedEvent) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string src = log_path("sweep_drive_square_10mx10m_5cm.log");
  const auto all = read_log_file(src);
  Bytes bytes = read_bytes(src);
  // Overwrite the sync word and header of event 2000 with noise.
  for (uint64_t i = 0; i < 16; ++i) bytes[all[2000].file_offset + i] = static_cast<uint8_t>(0x5A ^ i);
  const auto path = test::scratch_dir("real_corrupt") / "corrupt.log";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  std::vector<LogProblem> problems;
  const auto events = read_log_file(path.string(), &problems);
  EXPECT_EQ(events.size(), all.size() - 1);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, LogProblem::Kind::kCorrupt);
  EXPECT_EQ(problems[0].offset, all[2000].file_offset);
  EXPECT_EQ(problems[0].offset + problems[0].skipped_bytes, all[2001].file_offset);
}

}  // namespace
}  // namespace botlab
