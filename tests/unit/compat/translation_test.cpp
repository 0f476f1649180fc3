// The unit conversions between the two MBot generations (botlab/compat/translation.hpp), each
// checked against the firmware's own equations or as a property (round trips, signs of motion).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "botlab/compat/channel_map.hpp"
#include "botlab/compat/translation.hpp"

namespace botlab::compat {
namespace {

constexpr double kPiD = 3.14159265358979323846;

TEST(CompatGyro, DegreesAndRadiansPerSecond) {
  EXPECT_FLOAT_EQ(gyro_dps_from_radps(static_cast<float>(kPiD)), 180.0f);
  EXPECT_FLOAT_EQ(gyro_radps_from_dps(90.0f), static_cast<float>(kPiD / 2));
  EXPECT_FLOAT_EQ(gyro_dps_from_radps(0.0f), 0.0f);
  // The stock firmware's full scale: 250 deg/s over int16 (GYRO_2_RADS * 250 per count).
  const float full_scale_radps = 32767.0f * 5.326484731e-07f * 250.0f;
  EXPECT_NEAR(gyro_dps_from_radps(full_scale_radps), 250.0f, 0.01f);
}

TEST(CompatQuaternion, KnownRotations) {
  const auto yaw90 = quaternion_from_rpy({0.0f, 0.0f, static_cast<float>(kPiD / 2)});
  EXPECT_NEAR(yaw90[0], std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(yaw90[1], 0.0, 1e-6);
  EXPECT_NEAR(yaw90[2], 0.0, 1e-6);
  EXPECT_NEAR(yaw90[3], std::sqrt(0.5), 1e-6);
  const auto roll90 = quaternion_from_rpy({static_cast<float>(kPiD / 2), 0.0f, 0.0f});
  EXPECT_NEAR(roll90[1], std::sqrt(0.5), 1e-6);
  const auto identity = quaternion_from_rpy({0.0f, 0.0f, 0.0f});
  EXPECT_FLOAT_EQ(identity[0], 1.0f);
}

TEST(CompatQuaternion, AnglesRoundTripAndQuaternionsAreUnitWithNonNegativeW) {
  for (double roll = -3.0; roll <= 3.0; roll += 0.5) {
    for (double pitch = -1.5; pitch <= 1.5; pitch += 0.25) {
      for (double yaw = -3.1; yaw <= 3.1; yaw += 0.4) {
        const std::array<float, 3> rpy{static_cast<float>(roll), static_cast<float>(pitch), static_cast<float>(yaw)};
        const auto q = quaternion_from_rpy(rpy);
        const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        EXPECT_NEAR(norm, 1.0, 1e-6);
        EXPECT_GE(q[0], 0.0f);
        const auto back = rpy_from_quaternion(q);
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(back[i], rpy[i], 2e-4) << roll << " " << pitch << " " << yaw << " axis " << i;
      }
    }
  }
}

MbotImu stock_imu() {
  MbotImu m;
  m.utime = 5000;
  m.gyro_radps = {0.1f, -0.2f, 1.0f};
  m.accel_mps2 = {0.1f, 0.2f, -9.81f};
  m.mag_ut = {20.0f, -5.0f, 40.0f};
  m.temp_c = 0.0f;
  // The stock Classic: the game rotation vector fills the quaternion, angles_rpy stays 0.
  m.quaternion_wxyz = quaternion_from_rpy({0.0f, 0.0f, 0.5f});
  m.angles_rpy_rad = {0.0f, 0.0f, 0.0f};
  return m;
}

TEST(CompatImu, CurrentToBotlabConvertsTheGyroAndTakesAnglesFromAUnitQuaternion) {
  const CompatOptions o;
  const auto t = imu_to_botlab(stock_imu(), o);
  ASSERT_TRUE(t.ok());
  const BotlabImu& b = *t.message;
  EXPECT_EQ(b.utime, 5000);
  EXPECT_NEAR(b.gyro_dps[2], 57.29578, 1e-4);
  EXPECT_NEAR(b.gyro_dps[1], -11.459156, 1e-4);
  EXPECT_EQ(b.accel_mps2, stock_imu().accel_mps2);
  EXPECT_EQ(b.mag_ut, stock_imu().mag_ut);
  EXPECT_NEAR(b.tait_bryan_rad[2], 0.5, 1e-6);
  EXPECT_NEAR(b.tait_bryan_rad[0], 0.0, 1e-6);
}

TEST(CompatImu, AutoFallsBackToRpyWithoutAUnitQuaternionAndTheSourceCanBeForced) {
  MbotImu m = stock_imu();
  m.quaternion_wxyz = {0.0f, 0.0f, 0.0f, 0.0f};
  m.angles_rpy_rad = {0.1f, 0.2f, 0.3f};
  CompatOptions o;
  auto t = imu_to_botlab(m, o);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.message->tait_bryan_rad, m.angles_rpy_rad);

  o.imu_angles = ImuAnglesSource::kQuaternion;
  t = imu_to_botlab(m, o);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.message->tait_bryan_rad, (std::array<float, 3>{0.0f, 0.0f, 0.0f}));
  EXPECT_NE(t.note.find("zero quaternion"), std::string::npos);

  m = stock_imu();
  o.imu_angles = ImuAnglesSource::kRpy;
  t = imu_to_botlab(m, o);
  EXPECT_EQ(t.message->tait_bryan_rad, m.angles_rpy_rad);
}

TEST(CompatImu, BotlabToCurrentAndBack) {
  BotlabImu b;
  b.utime = 77;
  b.gyro_dps = {10.0f, -20.0f, 90.0f};
  b.accel_mps2 = {0.5f, -0.5f, 9.8f};
  b.mag_ut = {1.0f, 2.0f, 3.0f};
  b.tait_bryan_rad = {0.05f, -0.1f, 2.0f};
  b.temp_c = 31.5f;
  const auto m = imu_to_mbot(b);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m.message->gyro_radps[2], kPiD / 2, 1e-6);
  EXPECT_EQ(m.message->angles_rpy_rad, b.tait_bryan_rad);
  EXPECT_FLOAT_EQ(m.message->temp_c, 31.5f);
  const auto back = imu_to_botlab(*m.message, CompatOptions{});
  ASSERT_TRUE(back.ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back.message->gyro_dps[i], b.gyro_dps[i], 1e-4);
    EXPECT_NEAR(back.message->tait_bryan_rad[i], b.tait_bryan_rad[i], 1e-5);
  }
}

// Raw MBOT_ENCODERS deltas as the stock Classic firmware would produce them for a body motion:
// its wheel speeds are w_left = (vx - b wz) / r, w_right = (-vx - b wz) / r after the robot's
// encoder polarity, so raw = polarity * speed (polarity is +-1).
MbotEncoders raw_deltas_for(double vx, double wz, const CompatOptions& o) {
  const double r = 0.04183, b = 0.07786, dt = 0.01, ticks_per_rad = 48.0 * 78.0 / (2 * kPiD);
  const double w_left = (vx - b * wz) / r, w_right = (-vx - b * wz) / r;
  MbotEncoders m;
  m.utime = 1000;
  m.delta_ticks[o.left_motor_slot] =
      static_cast<int32_t>(std::lround(o.encoder_polarity[o.left_motor_slot] * w_left * dt * ticks_per_rad));
  m.delta_ticks[o.right_motor_slot] =
      static_cast<int32_t>(std::lround(o.encoder_polarity[o.right_motor_slot] * w_right * dt * ticks_per_rad));
  m.ticks = {m.delta_ticks[0] * 10LL, m.delta_ticks[1] * 10LL, m.delta_ticks[2] * 10LL};
  m.delta_time_us = 10000;
  return m;
}

TEST(CompatEncoders, ForwardIsPositiveOnBothWheelsAndATurnSplitsThemForAnyPolarityAndSlots) {
  for (int left_slot : {0, 2}) {
    for (int pl : {1, -1}) {
      for (int pr : {1, -1}) {
        CompatOptions o;
        o.left_motor_slot = left_slot;
        o.right_motor_slot = 1;
        o.encoder_polarity = {1, 1, 1};
        o.encoder_polarity[left_slot] = pl;
        o.encoder_polarity[1] = pr;
        const auto forward = encoders_to_botlab(raw_deltas_for(0.3, 0.0, o), o);
        ASSERT_TRUE(forward.ok());
        EXPECT_GT(forward.message->left_delta, 0);
        EXPECT_GT(forward.message->right_delta, 0);
        EXPECT_EQ(forward.message->left_delta, forward.message->right_delta);
        EXPECT_GT(forward.message->left_ticks, 0);
        const auto ccw = encoders_to_botlab(raw_deltas_for(0.0, 1.0, o), o);  // counter-clockwise in place
        EXPECT_LT(ccw.message->left_delta, 0);
        EXPECT_GT(ccw.message->right_delta, 0);
        EXPECT_TRUE(forward.note.empty()) << forward.note;
      }
    }
  }
}

TEST(CompatEncoders, DeltasBeyondInt16SaturateAndSaySo) {
  CompatOptions o;
  MbotEncoders m;
  m.delta_ticks = {40000, -40000, 0};
  const auto t = encoders_to_botlab(m, o);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.message->left_delta, 32767);
  EXPECT_EQ(t.message->right_delta, 32767);  // right is mirrored: -(-40000)
  EXPECT_NE(t.note.find("saturated"), std::string::npos);
}

TEST(CompatEncoders, BotlabToCurrentAndBackIsExactAndDeltaTimeFollowsTheMessages) {
  CompatOptions o;
  o.encoder_polarity = {-1, 1, 1};
  DeltaTimeTracker tracker;
  BotlabEncoders b{1'000'000, 12345, -678, 12, -3};
  auto m = encoders_to_mbot(b, o, tracker);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m.message->ticks[0], -12345);
  EXPECT_EQ(m.message->ticks[1], 678);
  EXPECT_EQ(m.message->ticks[2], 0);
  EXPECT_EQ(m.message->delta_time_us, 0);
  EXPECT_NE(m.note.find("first message"), std::string::npos);
  const auto back = encoders_to_botlab(*m.message, o);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.message->left_ticks, b.left_ticks);
  EXPECT_EQ(back.message->right_ticks, b.right_ticks);
  EXPECT_EQ(back.message->left_delta, b.left_delta);
  EXPECT_EQ(back.message->right_delta, b.right_delta);
  EXPECT_EQ(back.message->utime, b.utime);

  b.utime += 10'000;
  m = encoders_to_mbot(b, o, tracker);
  EXPECT_EQ(m.message->delta_time_us, 10'000);
  EXPECT_TRUE(m.note.empty());
  m = encoders_to_mbot(b, o, tracker);  // the same utime again
  EXPECT_EQ(m.message->delta_time_us, 0);
  EXPECT_NE(m.note.find("did not advance"), std::string::npos);
  b.utime += int64_t{5'000'000'000};
  m = encoders_to_mbot(b, o, tracker);
  EXPECT_EQ(m.message->delta_time_us, 2147483647);
  EXPECT_NE(m.note.find("saturated"), std::string::npos);
}

TEST(CompatVelocity, SameUnitsVyDroppedWithANoteNonFiniteRefused) {
  auto t = velocity_to_botlab(MbotTwist2D{9, 0.25f, 0.0f, -1.5f});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.message->utime, 9);
  EXPECT_FLOAT_EQ(t.message->trans_v_mps, 0.25f);
  EXPECT_FLOAT_EQ(t.message->angular_v_radps, -1.5f);
  EXPECT_TRUE(t.note.empty());
  t = velocity_to_botlab(MbotTwist2D{9, 0.25f, 0.1f, 0.0f});
  ASSERT_TRUE(t.ok());
  EXPECT_NE(t.note.find("vy"), std::string::npos);
  EXPECT_FALSE(velocity_to_botlab(MbotTwist2D{9, NAN, 0.0f, 0.0f}).ok());
  EXPECT_FALSE(velocity_to_botlab(MbotTwist2D{9, 0.0f, 0.0f, INFINITY}).ok());

  const auto m = velocity_to_mbot(BotlabMotorCommand{10, -0.2f, 0.7f});
  ASSERT_TRUE(m.ok());
  EXPECT_FLOAT_EQ(m.message->vx_mps, -0.2f);
  EXPECT_FLOAT_EQ(m.message->vy_mps, 0.0f);
  EXPECT_FLOAT_EQ(m.message->wz_radps, 0.7f);
  const auto refused = velocity_to_mbot(BotlabMotorCommand{10, NAN, 0.0f});
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.note.find("not finite"), std::string::npos);
}

TEST(CompatExploration, EveryStateAndStatusGoesBothWaysByMeaning) {
  CompatOptions o;
  o.team_number = 12;
  for (int s = 0; s < 5; ++s) {
    for (int p = 0; p < 3; ++p) {
      const MbotExplorationStatus m{100, kMbotExplorationNumbering.state_codes[s],
                                    kMbotExplorationNumbering.progress_codes[p]};
      const auto b = exploration_to_botlab(m, o);
      ASSERT_TRUE(b.ok());
      EXPECT_EQ(b.message->team_number, 12);
      EXPECT_EQ(b.message->state, kBotlabExplorationNumbering.state_codes[s]);
      EXPECT_EQ(b.message->status, kBotlabExplorationNumbering.progress_codes[p]);
      EXPECT_EQ(exploration_state_of(b.message->state, kBotlabExplorationNumbering), static_cast<ExplorationState>(s));
      const auto back = exploration_to_mbot(*b.message);
      ASSERT_TRUE(back.ok());
      EXPECT_EQ(back.message->state, m.state);
      EXPECT_EQ(back.message->status, m.status);
      EXPECT_EQ(back.message->utime, 100);
    }
  }
}

TEST(CompatExploration, CodesTheSetDoesNotDefineAreRefusedByName) {
  const auto bad_state = exploration_to_botlab(MbotExplorationStatus{1, 7, 0}, CompatOptions{});
  EXPECT_FALSE(bad_state.ok());
  EXPECT_NE(bad_state.note.find("state 7"), std::string::npos);
  const auto bad_status = exploration_to_mbot(BotlabExplorationStatus{1, 0, 1, -1});
  EXPECT_FALSE(bad_status.ok());
  EXPECT_NE(bad_status.note.find("status -1"), std::string::npos);
}

TEST(CompatOdometryReset, StampedWithTheGivenTimeAndNonFiniteRefused) {
  const auto m = odometry_reset_to_mbot(BotlabOdometryReset{1.0f, -2.0f, 0.5f}, 4242);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m.message->utime, 4242);
  EXPECT_FLOAT_EQ(m.message->y_m, -2.0f);
  const auto b = odometry_reset_to_botlab(*m.message);
  ASSERT_TRUE(b.ok());
  EXPECT_FLOAT_EQ(b.message->theta_rad, 0.5f);
  EXPECT_FALSE(odometry_reset_to_botlab(MbotPose2D{1, NAN, 0.0f, 0.0f}).ok());
}

TEST(CompatOptions, EachBadFieldIsNamed) {
  EXPECT_NO_THROW(CompatOptions{}.check());
  auto expect_named = [](CompatOptions o, const std::string& field) {
    try {
      o.check();
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  CompatOptions o;
  o.left_motor_slot = 3;
  expect_named(o, "left_motor_slot");
  o = {};
  o.right_motor_slot = -1;
  expect_named(o, "right_motor_slot");
  o = {};
  o.right_motor_slot = 0;
  expect_named(o, "must differ");
  o = {};
  o.encoder_polarity = {1, 0, 1};
  expect_named(o, "encoder_polarity");
  o = {};
  o.quaternion_norm_tolerance = 0.0;
  expect_named(o, "quaternion_norm_tolerance");
}

TEST(CompatChannelMap, RenamedPairsDifferInNameSharedOnesDoNotAndNoChannelTypeIsListedTwice) {
  std::set<std::string> mbot_side, botlab_side;
  for (const ChannelPair& p : channel_pairs()) {
    if (p.correspondence == Correspondence::kRenamed) {
      EXPECT_NE(p.mbot_channel, p.botlab_channel);
    }
    if (p.correspondence == Correspondence::kShared) {
      EXPECT_EQ(p.mbot_channel, p.botlab_channel);
    }
    EXPECT_TRUE(mbot_side.insert(p.mbot_channel + " " + p.mbot_type).second) << p.mbot_channel;
    EXPECT_TRUE(botlab_side.insert(p.botlab_channel + " " + p.botlab_type).second) << p.botlab_channel;
  }
  EXPECT_TRUE(mbot_side.count("MBOT_VEL_CMD twist2D_t"));
  EXPECT_TRUE(botlab_side.count("MBOT_MOTOR_COMMAND mbot_motor_command_t"));
}

}  // namespace
}  // namespace botlab::compat
