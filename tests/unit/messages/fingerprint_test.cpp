// The message definitions must be BotLab's exactly: identical definitions give identical LCM
// fingerprints, which is what lets the real logs decode.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "botlab/messages/channels.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "lcmtypes/timestamp_t.hpp"

namespace {

uint64_t hash_of(int64_t h) { return static_cast<uint64_t>(h); }

TEST(Fingerprints, MatchTheFourGivenInTheBotlabReference) {
  EXPECT_EQ(hash_of(lcmtypes::pose_xyt_t::getHash()), 0x1f317af1246276acULL);
  EXPECT_EQ(hash_of(lcmtypes::lidar_t::getHash()), 0x89dc5b879a5056cfULL);
  EXPECT_EQ(hash_of(lcmtypes::occupancy_grid_t::getHash()), 0xd5447e494a66cc92ULL);
  EXPECT_EQ(hash_of(lcmtypes::robot_path_t::getHash()), 0xefadf583af374079ULL);
}

// Read off the real 2017 BotLab logs (first 8 data bytes of each channel's events).
TEST(Fingerprints, MatchTheRealLogs) {
  EXPECT_EQ(hash_of(lcmtypes::mbot_encoder_t::getHash()), 0xa8b04e85ffa9d1d1ULL);
  EXPECT_EQ(hash_of(lcmtypes::mbot_imu_t::getHash()), 0x5d3f1ec742142382ULL);
  EXPECT_EQ(hash_of(lcmtypes::mbot_motor_command_t::getHash()), 0xe817386df0c405a3ULL);
  EXPECT_EQ(hash_of(lcmtypes::particles_t::getHash()), 0xe2a767ec6d2ab420ULL);
  EXPECT_EQ(hash_of(lcmtypes::timestamp_t::getHash()), 0x4d0d41c1f105b12fULL);
  EXPECT_EQ(hash_of(lcmtypes::message_received_t::getHash()), 0x1eae5c6080a6edc7ULL);
}

TEST(Fingerprints, OdometryAndPoseShareOneAndTheChannelPicksTheName) {
  EXPECT_EQ(lcmtypes::odometry_t::getHash(), lcmtypes::pose_xyt_t::getHash());
  const uint64_t fp = hash_of(lcmtypes::pose_xyt_t::getHash());
  EXPECT_EQ(botlab::type_display_name(fp, "ODOMETRY"), "odometry_t");
  EXPECT_EQ(botlab::type_display_name(fp, "TRUE_POSE"), "pose_xyt_t");
  EXPECT_EQ(botlab::type_display_name(fp, "SOMETHING_ELSE"), "pose_xyt_t");
}

// Every channel the stack publishes has its expected type (log tools name and check them).
TEST(Fingerprints, EveryPublishedChannelHasItsExpectedType) {
  const std::pair<const char*, const char*> published[] = {
      {botlab::channels::kSlamPose, "pose_xyt_t"},
      {botlab::channels::kSlamMap, "occupancy_grid_t"},
      {botlab::channels::kSlamParticles, "particles_t"},
      {botlab::channels::kSlamHypotheses, "particles_t"},
      {botlab::channels::kExplorationStatus, "exploration_status_t"},
      {botlab::channels::kExplorationTour, "robot_path_t"},
      {botlab::channels::kControllerPath, "robot_path_t"},
  };
  for (const auto& [channel, type] : published) {
    const botlab::MessageType* expected = botlab::expected_type_for_channel(channel);
    ASSERT_NE(expected, nullptr) << channel;
    EXPECT_EQ(std::string(expected->name), type) << channel;
  }
}

TEST(Fingerprints, UnknownFingerprintIsNamedInHex) {
  EXPECT_EQ(botlab::type_display_name(0x0123456789abcdefULL, "X"), "unknown 0x0123456789abcdef");
}

TEST(Fingerprints, EveryKnownTypeIsDistinctExceptTheOdometryAlias) {
  const auto& types = botlab::known_message_types();
  for (std::size_t i = 0; i < types.size(); ++i) {
    for (std::size_t j = i + 1; j < types.size(); ++j) {
      if (types[i].name == "pose_xyt_t" && types[j].name == "odometry_t") continue;
      EXPECT_NE(types[i].fingerprint, types[j].fingerprint) << types[i].name << " vs " << types[j].name;
    }
  }
}

}  // namespace
