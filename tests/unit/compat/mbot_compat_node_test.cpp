// MbotCompatNode: routes by channel and fingerprint, and no echo loops when both directions run
// on one bus (the in-process MessageBus delivers a node's output back to it, as LCM does).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "botlab/compat/channel_map.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/mbot_compat_node.hpp"
#include "botlab/nodes/message_bus.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/reset_odometry_t.hpp"
#include "mbot_lcm_msgs/exploration_status_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"
#include "mbot_lcm_msgs/pose2D_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"
#include "tests/support/node_messages.hpp"

namespace botlab {
namespace {

MbotCompatNodeOptions to(CompatDirection d) {
  MbotCompatNodeOptions o;
  o.to = d;
  return o;
}

lcmtypes::mbot_imu_t botlab_imu(int64_t utime) {
  lcmtypes::mbot_imu_t m{};
  m.utime = utime;
  m.gyro[2] = 90.0f;
  m.tb_angles[2] = 0.5f;
  m.accel[2] = 9.81f;
  return m;
}

mbot_lcm_msgs::mbot_imu_t stock_imu(int64_t utime) {
  mbot_lcm_msgs::mbot_imu_t m{};
  m.utime = utime;
  m.gyro[2] = static_cast<float>(3.14159265358979 / 2);
  m.angles_quat[0] = 1.0f;
  return m;
}

TEST(MbotCompatNode, EveryTranslatedOrRenamedPairOfTheTableHasARouteEachWay) {
  MbotCompatNode node(to(CompatDirection::kBoth));
  std::set<std::string> routes;
  for (const auto& s : node.routes())
    routes.insert(s.from_channel + " " + s.from_type + " -> " + s.to_channel + " " + s.to_type);
  std::size_t expected = 0;
  for (const auto& p : compat::channel_pairs()) {
    if (p.correspondence == compat::Correspondence::kShared) continue;
    expected += 2;
    const std::string mbot_type = "mbot_lcm_msgs." + p.mbot_type;
    EXPECT_TRUE(routes.count(p.mbot_channel + " " + mbot_type + " -> " + p.botlab_channel + " " + p.botlab_type))
        << p.mbot_channel;
    EXPECT_TRUE(routes.count(p.botlab_channel + " " + p.botlab_type + " -> " + p.mbot_channel + " " + mbot_type))
        << p.botlab_channel;
  }
  EXPECT_EQ(routes.size(), expected);
}

TEST(MbotCompatNode, OneWayReadsOnlyTheSourceSetsChannels) {
  const MbotCompatNode to_botlab(to(CompatDirection::kToBotlab));
  const std::vector<std::string> from_mbot = to_botlab.input_channels();
  EXPECT_EQ(std::set<std::string>(from_mbot.begin(), from_mbot.end()),
            (std::set<std::string>{"MBOT_ODOMETRY", "MBOT_VEL_CMD", "MBOT_ENCODERS", "MBOT_IMU", "EXPLORATION_STATUS",
                                   "MBOT_ODOMETRY_RESET"}));
  const MbotCompatNode to_mbot(to(CompatDirection::kToMbot));
  const std::vector<std::string> from_botlab = to_mbot.input_channels();
  EXPECT_EQ(std::set<std::string>(from_botlab.begin(), from_botlab.end()),
            (std::set<std::string>{"ODOMETRY", "MBOT_MOTOR_COMMAND", "MBOT_ENCODERS", "MBOT_IMU", "EXPLORATION_STATUS",
                                   "RESET_ODOMETRY"}));
}

TEST(MbotCompatNode, TheOtherSetsMessageOnASharedChannelIsLeftAloneOneWay) {
  MbotCompatNode node(to(CompatDirection::kToBotlab));
  EXPECT_TRUE(node.handle("MBOT_IMU", encode_message(botlab_imu(1)), 0).empty());
  EXPECT_EQ(node.counters().other_types, 1u);
  const auto out = node.handle("MBOT_IMU", encode_message(stock_imu(2)), 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].channel, "MBOT_IMU");
  const auto imu = decode_message<lcmtypes::mbot_imu_t>(out[0].data);
  ASSERT_TRUE(imu);
  EXPECT_NEAR(imu->gyro[2], 90.0f, 1e-4);
  EXPECT_EQ(imu->utime, 2);
}

// Both directions on one bus: every message is translated once and its translation, heard
// back, is dropped; nothing loops.
TEST(MbotCompatNode, BothWaysOnOneBusTranslatesEachMessageOnceWithoutLoops) {
  MbotCompatNode node(to(CompatDirection::kBoth));
  MessageBus bus;
  std::map<std::string, int> seen;  // "channel fingerprint" -> count
  bus.add_sink([&](TimestampUs, const std::string& channel, const std::vector<uint8_t>& data) {
    ++seen[channel + " " + hex_fingerprint(read_fingerprint(data).value_or(0))];
  });
  bus.attach(node);
  const std::vector<uint8_t> odo = test::odometry_bytes(10, {1.0, 0.0, 0.0});
  mbot_lcm_msgs::twist2D_t vel{};
  vel.utime = 11;
  vel.vx = 0.2f;
  lcmtypes::mbot_encoder_t enc{};
  enc.utime = 12;
  enc.leftticks = 100;
  lcmtypes::exploration_status_t status{};
  status.utime = 13;
  status.state = 1;
  for (int i = 0; i < 3; ++i) {
    bus.publish(100 + i, "ODOMETRY", odo);
    bus.publish(100 + i, "MBOT_VEL_CMD", encode_message(vel));
    bus.publish(100 + i, "MBOT_IMU", encode_message(botlab_imu(20 + i)));
    bus.publish(100 + i, "MBOT_IMU", encode_message(stock_imu(30 + i)));
    bus.publish(100 + i, "MBOT_ENCODERS", encode_message(enc));
    bus.publish(100 + i, "EXPLORATION_STATUS", encode_message(status));
  }
  const auto fp = [](int64_t h) { return hex_fingerprint(static_cast<uint64_t>(h)); };
  EXPECT_EQ(seen["ODOMETRY " + fp(lcmtypes::odometry_t::getHash())], 3);
  EXPECT_EQ(seen["MBOT_ODOMETRY " + fp(mbot_lcm_msgs::pose2D_t::getHash())], 3);
  EXPECT_EQ(seen["MBOT_VEL_CMD " + fp(mbot_lcm_msgs::twist2D_t::getHash())], 3);
  EXPECT_EQ(seen["MBOT_MOTOR_COMMAND " + fp(lcmtypes::mbot_motor_command_t::getHash())], 3);
  // Two IMU sources of three messages each, each translated once: six of each layout.
  EXPECT_EQ(seen["MBOT_IMU " + fp(lcmtypes::mbot_imu_t::getHash())], 6);
  EXPECT_EQ(seen["MBOT_IMU " + fp(mbot_lcm_msgs::mbot_imu_t::getHash())], 6);
  EXPECT_EQ(seen["MBOT_ENCODERS " + fp(mbot_lcm_msgs::mbot_encoders_t::getHash())], 3);
  EXPECT_EQ(seen["EXPLORATION_STATUS " + fp(mbot_lcm_msgs::exploration_status_t::getHash())], 3);
  EXPECT_EQ(bus.delivered(), 2u * 18u);
  EXPECT_EQ(node.counters().echoes_dropped, 18u);
}

TEST(MbotCompatNode, UndecodableAndRefusedMessagesAreCountedNotPublished) {
  MbotCompatNode node(to(CompatDirection::kBoth));
  std::vector<uint8_t> cut = encode_message(stock_imu(1));
  cut.resize(cut.size() - 4);
  EXPECT_TRUE(node.handle("MBOT_IMU", cut, 0).empty());
  lcmtypes::mbot_motor_command_t bad{};
  bad.trans_v = NAN;
  EXPECT_TRUE(node.handle("MBOT_MOTOR_COMMAND", encode_message(bad), 0).empty());
  lcmtypes::exploration_status_t unknown{};
  unknown.state = 9;
  EXPECT_TRUE(node.handle("EXPLORATION_STATUS", encode_message(unknown), 0).empty());
  std::map<std::string, CompatRouteStats> by_route;
  for (const auto& s : node.routes()) by_route[s.from_channel + " " + s.from_type] = s;
  EXPECT_EQ(by_route["MBOT_IMU mbot_lcm_msgs.mbot_imu_t"].undecodable, 1u);
  EXPECT_EQ(by_route["MBOT_IMU mbot_lcm_msgs.mbot_imu_t"].translated, 0u);
  EXPECT_EQ(by_route["MBOT_MOTOR_COMMAND mbot_motor_command_t"].refused, 1u);
  EXPECT_EQ(by_route["EXPLORATION_STATUS exploration_status_t"].refused, 1u);
  EXPECT_NE(by_route["EXPLORATION_STATUS exploration_status_t"].last_note.find("state 9"), std::string::npos);
  EXPECT_TRUE(node.handle("MBOT_IMU", {1, 2, 3}, 0).empty());  // too short for a fingerprint
}

TEST(MbotCompatNode, OdometryIsCopiedByteForByteAndTheResetGetsTheReceiveTime) {
  MbotCompatNode node(to(CompatDirection::kBoth));
  mbot_lcm_msgs::pose2D_t pose{};
  pose.utime = 5;
  pose.theta = 1.25f;
  const auto bytes = encode_message(pose);
  const auto out = node.handle("MBOT_ODOMETRY", bytes, 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].channel, "ODOMETRY");
  EXPECT_EQ(out[0].data, bytes);
  lcmtypes::reset_odometry_t reset{};
  reset.x = 2.0f;
  const auto r = node.handle("RESET_ODOMETRY", encode_message(reset), 777);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].channel, "MBOT_ODOMETRY_RESET");
  const auto p = decode_message<mbot_lcm_msgs::pose2D_t>(r[0].data);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->utime, 777);
  EXPECT_FLOAT_EQ(p->x, 2.0f);
}

TEST(MbotCompatNode, BadOptionsAndDirectionsAreErrors) {
  EXPECT_EQ(parse_compat_direction("mbot"), CompatDirection::kToMbot);
  EXPECT_THROW(parse_compat_direction("sideways"), std::invalid_argument);
  MbotCompatNodeOptions o;
  o.translation.encoder_polarity = {1, 2, 1};
  EXPECT_THROW(MbotCompatNode{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab
