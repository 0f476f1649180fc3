// The LCM edge: message conversion, the log and live publishers, and the command sources.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "botlab/common/input_error.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "sim/lib/scripts.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/node/command_log.hpp"
#include "sim/node/lcm_command_source.hpp"
#include "sim/node/message_observer.hpp"
#include "sim/node/sim_messages.hpp"
#include "sim_test_support.hpp"

namespace botlab::sim {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("sim_node_" + name)).string();
}

TEST(SimMessages, EncoderDeltasSaturateToInt16) {
  const auto m = to_encoder_message({5, 100000, -3, 40000, -40000});
  EXPECT_EQ(m.utime, 5);
  EXPECT_EQ(m.leftticks, 100000);
  EXPECT_EQ(m.rightticks, -3);
  EXPECT_EQ(m.left_delta, 32767);
  EXPECT_EQ(m.right_delta, -32768);
}

TEST(SimMessages, ImuGyroIsInDegreesPerSecondAndYawInRadians) {
  ImuReading r;
  r.utime = 9;
  r.gyro_z_radps = 0.5;
  r.yaw_rad = -1.25;
  r.accel_z_mps2 = 9.80665;
  const auto m = to_imu_message(r);
  EXPECT_FLOAT_EQ(m.gyro[2], 28.647890f);  // mbot_imu_t: deg/s, as BotLab's robots publish
  r.gyro_z_radps = kPi;
  EXPECT_FLOAT_EQ(to_imu_message(r).gyro[2], 180.0f);
  EXPECT_EQ(m.tb_angles[2], -1.25f);
  EXPECT_EQ(m.gyro[0], 0.0f);
  EXPECT_FLOAT_EQ(m.accel[2], 9.80665f);
}

TEST(SimMessages, LidarKeepsEveryRay) {
  LidarScan scan;
  scan.utime = 100;
  scan.rays = {{1.5, 6.0, 100, 47.0}, {0.0, 5.9, 433, 0.0}};
  const auto m = to_lidar_message(scan);
  ASSERT_EQ(m.num_ranges, 2);
  EXPECT_EQ(m.ranges[0], 1.5f);
  EXPECT_EQ(m.thetas[1], 5.9f);
  EXPECT_EQ(m.times[1], 433);
  EXPECT_EQ(m.intensities[1], 0.0f);
}

TEST(MessageObserver, LogHoldsBotLabChannelsWithKnownTypesInTimeOrder) {
  const World room = testing::square_room(2.0);
  CommandList commands(square_script({}));
  Simulation sim(room, SimOptions{}, commands);
  const std::string path = temp_path("run.log");
  {
    LogWriter writer(path);
    MessageObserver out(log_publisher(writer));
    sim.add_observer(out);
    sim.run_until(2000000);
    writer.flush();
  }
  std::vector<LogProblem> problems;
  const auto events = read_log_file(path, &problems);
  EXPECT_TRUE(problems.empty());
  std::map<std::string, int> counts;
  TimestampUs last = 0;
  for (const LogEvent& e : events) {
    ++counts[e.channel];
    const auto fp = read_fingerprint(e.data);
    ASSERT_TRUE(fp.has_value());
    const MessageType* type = identify_type(*fp, e.channel);
    ASSERT_NE(type, nullptr) << e.channel;
    EXPECT_EQ(type, expected_type_for_channel(e.channel)) << e.channel;
    EXPECT_TRUE(type->decodes(e.data)) << e.channel;
    EXPECT_GE(e.timestamp_us, last);
    last = e.timestamp_us;
  }
  EXPECT_EQ(counts[channels::kOdometry], 201);
  EXPECT_EQ(counts[channels::kEncoders], 201);
  EXPECT_EQ(counts[channels::kImu], 201);
  EXPECT_EQ(counts[channels::kTruePose], 201);
  EXPECT_EQ(counts[channels::kLidar], 20);         // the 20th completes at 1.99967 s
  EXPECT_EQ(counts[channels::kMotorCommand], 41);  // the script's 20 Hz commands, 0 to 2 s
  std::filesystem::remove(path);
}

TEST(MessageObserver, LogsReceivedBodyCommandsAtTheirTickWithTheirOwnUtime) {
  const World room = testing::square_room(2.0);
  // Arrive between ticks (the firmware sees each at the next 10 ms tick); one wheel command.
  CommandList commands({MotorCommand::body_velocity(3000, 0.1, 0.2), MotorCommand::wheel_speeds(4000, 0.1, 0.1),
                        MotorCommand::body_velocity(25000, std::nan(""), 0.0)});
  SimOptions o;
  o.lidar.enabled = false;
  Simulation sim(room, o, commands);
  std::vector<std::pair<TimestampUs, lcmtypes::mbot_motor_command_t>> logged;
  MessageObserver out([&](TimestampUs t, const std::string& channel, const std::vector<uint8_t>& data) {
    if (channel != channels::kMotorCommand) return;
    auto m = decode_message<lcmtypes::mbot_motor_command_t>(data);
    ASSERT_TRUE(m.has_value());
    logged.emplace_back(t, *m);
  });
  sim.add_observer(out);
  sim.run_until(100000);
  ASSERT_EQ(logged.size(), 2u);  // the wheel-speed command has no BotLab message
  EXPECT_EQ(logged[0].first, 10000);
  EXPECT_EQ(logged[0].second.utime, 3000);
  EXPECT_FLOAT_EQ(logged[0].second.angular_v, 0.2f);
  EXPECT_EQ(logged[1].first, 30000);
  EXPECT_TRUE(std::isnan(logged[1].second.trans_v));  // logged as received, refused after
  EXPECT_EQ(sim.stats().firmware.commands_rejected, 1u);
}

TEST(CommandLog, CommandsAreTimedFromTheLogsFirstEvent) {
  const std::string path = temp_path("commands.log");
  {
    LogWriter w(path);
    lcmtypes::pose_xyt_t pose{};
    w.write_message(1000000, channels::kTruePose, pose);  // the first event sets time zero
    lcmtypes::mbot_motor_command_t c{};
    c.trans_v = 0.25f;
    w.write_message(1500000, channels::kMotorCommand, c);
    c.trans_v = 0.0f;
    c.angular_v = 1.0f;
    w.write_message(2000000, channels::kMotorCommand, c);
    w.write(2100000, channels::kMotorCommand, {1, 2, 3});  // not the type
  }
  const CommandLog log = read_command_log(path);
  ASSERT_EQ(log.commands.size(), 2u);
  EXPECT_EQ(log.commands[0].utime, 500000);
  EXPECT_FLOAT_EQ(static_cast<float>(log.commands[0].a), 0.25f);
  EXPECT_EQ(log.commands[1].utime, 1000000);
  EXPECT_EQ(log.undecodable, 1u);
  std::filesystem::remove(path);
}

TEST(CommandLog, LogWithoutCommandsIsAnInputError) {
  const std::string path = temp_path("empty.log");
  {
    LogWriter w(path);
    lcmtypes::pose_xyt_t pose{};
    w.write_message(0, channels::kTruePose, pose);
  }
  EXPECT_THROW(read_command_log(path), InputError);
  EXPECT_THROW(read_command_log(temp_path("missing.log")), InputError);
  std::filesystem::remove(path);
}

TEST(LcmLive, CommandsArriveAndOutputsArePublishedOverMemq) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  LcmCommandSource source(lcm, channels::kMotorCommand);
  int odometry = 0;  // counted through the C API, as LcmCommandSource subscribes (see there)
  lcm_subscription_t* counter = lcm_subscribe(
      lcm.getUnderlyingLCM(), channels::kOdometry,
      [](const lcm_recv_buf_t*, const char*, void* n) { ++*static_cast<int*>(n); }, &odometry);

  lcmtypes::mbot_motor_command_t c{};
  c.trans_v = 0.2f;
  lcm.publish(channels::kMotorCommand, &c);
  std::vector<MotorCommand> arrived;
  source.poll(12345, arrived);
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].utime, 12345);
  EXPECT_FLOAT_EQ(static_cast<float>(arrived[0].a), 0.2f);

  const World room = testing::square_room(2.0);
  SimOptions o;
  o.lidar.enabled = false;
  Simulation sim(room, o, source);
  // The commands come from this LCM: publishing them again would feed them back (botlab-sim).
  MessageObserver out(lcm_publisher(lcm), MessageObserver::Commands::kSkip);
  sim.add_observer(out);
  lcm.publish(channels::kMotorCommand, &c);
  sim.run_until(1000000);  // the sim's own polls deliver its odometry to the subscriber
  EXPECT_GT(odometry, 90);
  EXPECT_GT(sim.true_pose().x, 0.02);  // the live command moved the robot until the watchdog
  EXPECT_EQ(sim.stats().firmware.commands_accepted, 1u);
  lcm_unsubscribe(lcm.getUnderlyingLCM(), counter);
}

}  // namespace
}  // namespace botlab::sim
