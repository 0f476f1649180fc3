// mbot_bridge end to end on one machine: a pseudo-terminal is the serial device, a fake
// firmware (the protocol library) sits on its far end, LCM is in-process (memq://). Every wait
// is for a condition, with a generous timeout; assertions are on values and counts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <functional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "botlab/bridge/bridge_node.hpp"
#include "fake_firmware.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_firmware_status_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "mbot_protocol/frame.h"
#include "mbot_protocol/topics.h"

namespace botlab::bridge {
namespace {

using testing::FakeFirmware;
using namespace std::chrono_literals;

struct Recorder {
  std::vector<lcmtypes::mbot_encoder_t> encoders;
  std::vector<lcmtypes::mbot_imu_t> imu;
  std::vector<lcmtypes::odometry_t> odometry;
  std::vector<lcmtypes::mbot_firmware_status_t> status;
  void on_encoders(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_encoder_t* m) {
    encoders.push_back(*m);
  }
  void on_imu(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_imu_t* m) { imu.push_back(*m); }
  void on_odometry(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::odometry_t* m) {
    odometry.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const lcmtypes::mbot_firmware_status_t* m) {
    status.push_back(*m);
  }
};

class Bridge : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir_template[] = "/tmp/mbot_bridge_test_XXXXXX";
    ASSERT_NE(mkdtemp(dir_template), nullptr);
    dir_ = dir_template;
    device_ = dir_ + "/ttyMBOT";
    ASSERT_TRUE(lcm_.good());
    lcm_.subscribe(channels::kEncoders, &Recorder::on_encoders, &rec_);
    lcm_.subscribe(channels::kImu, &Recorder::on_imu, &rec_);
    lcm_.subscribe(channels::kOdometry, &Recorder::on_odometry, &rec_);
    lcm_.subscribe(channels::kFirmwareStatus, &Recorder::on_status, &rec_);
  }
  void TearDown() override {
    node_.reset();
    firmware_.reset();
    rmdir(dir_.c_str());
  }

  // A bridge with quick reconnects and time syncs, on a firmware already plugged in.
  void start(std::chrono::milliseconds timesync_period = 1000ms) {
    firmware_ = std::make_unique<FakeFirmware>(device_);
    BridgeNodeOptions o;
    o.link.device = device_;
    o.link.baud = 115200;
    o.link.reconnect_initial = 5ms;
    o.link.reconnect_max = 50ms;
    o.link.timesync_period = timesync_period;
    node_ = std::make_unique<BridgeNode>(lcm_, o, [this](const std::string& line) { log_.push_back(line); });
    ASSERT_TRUE(run_until([&] { return node_->link().connected(); }));
  }

  // Spins the bridge and the fake firmware until done() or 20 s.
  bool run_until(const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!node_->spin_once(2ms)) return false;
      if (firmware_) firmware_->pump();
      if (done()) return true;
    }
    return false;
  }

  const LinkStats& stats() const { return node_->link().stats(); }

  std::string dir_;
  std::string device_;
  lcm::LCM lcm_{"memq://"};
  Recorder rec_;
  std::vector<std::string> log_;
  std::unique_ptr<FakeFirmware> firmware_;
  std::unique_ptr<BridgeNode> node_;
};

mbot_msg_odometry_t odometry(int64_t utime, float x) { return {utime, x, -0.5f, 1.25f}; }

TEST_F(Bridge, FirmwareMessagesArePublishedOnLcm) {
  start();
  firmware_->send(MBOT_TOPIC_ENCODERS, mbot_msg_encoders_t{100, 123456789012, -42, 40000, -7, 20000},
                  mbot_msg_encoders_encode);
  mbot_msg_imu_t imu{200, {0.1f, 0.2f, 0.3f}, {1, 2, 9.81f}, {4, 5, 6}, {0.01f, 0.02f, 0.03f}, 36.5f};
  firmware_->send(MBOT_TOPIC_IMU, imu, mbot_msg_imu_encode);
  firmware_->send(MBOT_TOPIC_ODOMETRY, odometry(300, 1.5f), mbot_msg_odometry_encode);
  mbot_msg_status_t status{};
  status.utime_us = 400;
  status.uptime_us = 5'000'000;
  status.loop_period_us = 10'000;
  status.exec_time_max_us = 900;
  status.exec_time_max_cycles = 112'500;
  status.rx.bad_payload_checksum = 3;
  status.imu_errors = 0xFFFFFFFFu;
  status.fw_version_minor = 4;
  status.protocol_version = MBOT_PROTOCOL_VERSION;
  status.calib_source = MBOT_CALIB_SOURCE_STORED;
  status.calib_valid = true;
  status.time_synced = true;
  status.imu_kind = MBOT_IMU_KIND_BHI160B;
  status.imu_load = 5;  // upload CRC mismatch
  firmware_->send(MBOT_TOPIC_STATUS, status, mbot_msg_status_encode);
  firmware_->send(MBOT_TOPIC_STATUS, status, mbot_msg_status_encode);  // unchanged: said once

  ASSERT_TRUE(run_until(
      [&] { return !rec_.encoders.empty() && !rec_.imu.empty() && !rec_.odometry.empty() && !rec_.status.empty(); }));
  const auto& e = rec_.encoders[0];
  EXPECT_EQ(e.utime, 100);
  EXPECT_EQ(e.leftticks, 123456789012);
  EXPECT_EQ(e.rightticks, -42);
  EXPECT_EQ(e.left_delta, 32767) << "int16 delta saturates";
  EXPECT_EQ(e.right_delta, -7);
  const auto& i = rec_.imu[0];
  EXPECT_EQ(i.utime, 200);
  EXPECT_NEAR(i.gyro[2], 0.3f * 57.2957795f, 1e-4);  // rad/s on the wire, deg/s in mbot_imu_t
  EXPECT_FLOAT_EQ(i.accel[2], 9.81f);
  EXPECT_FLOAT_EQ(i.mag[0], 4.0f);
  EXPECT_FLOAT_EQ(i.tb_angles[1], 0.02f);
  EXPECT_FLOAT_EQ(i.temp, 36.5f);
  const auto& o = rec_.odometry[0];
  EXPECT_EQ(o.utime, 300);
  EXPECT_FLOAT_EQ(o.x, 1.5f);
  EXPECT_FLOAT_EQ(o.y, -0.5f);
  EXPECT_FLOAT_EQ(o.theta, 1.25f);
  const auto& s = rec_.status[0];
  EXPECT_EQ(s.utime, 400);
  EXPECT_EQ(s.uptime_us, 5'000'000);
  EXPECT_EQ(s.exec_time_max_cycles, 112'500);
  EXPECT_EQ(s.rx_bad_payload_checksum, 3);
  EXPECT_EQ(s.imu_errors, 0xFFFFFFFFll);
  EXPECT_EQ(s.fw_version_minor, 4);
  EXPECT_EQ(s.calib_source, lcmtypes::mbot_firmware_status_t::CALIB_SOURCE_STORED);
  EXPECT_TRUE(s.calib_valid);
  EXPECT_TRUE(s.time_synced);
  EXPECT_EQ(s.imu_kind, lcmtypes::mbot_firmware_status_t::IMU_KIND_BHI160B);
  EXPECT_EQ(s.imu_load, 5);
  ASSERT_TRUE(run_until([&] { return rec_.status.size() >= 2; }));
  int imu_lines = 0;
  for (const auto& line : log_) {
    imu_lines += line == "firmware IMU: BHI160B NOT LOADED (upload CRC mismatch; odometry without the gyro)";
  }
  EXPECT_EQ(imu_lines, 1);
  EXPECT_EQ(stats().topics.at(MBOT_TOPIC_ODOMETRY).rx_frames, 1u);
}

TEST_F(Bridge, LcmCommandsReachTheFirmwareAsFrames) {
  start();
  lcmtypes::mbot_motor_command_t cmd;
  cmd.utime = 77;
  cmd.trans_v = 0.3f;
  cmd.angular_v = -1.2f;
  lcm_.publish(channels::kMotorCommand, &cmd);
  lcmtypes::reset_odometry_t reset;
  reset.x = 1.0f;
  reset.y = 2.0f;
  reset.theta = -3.0f;
  lcm_.publish(channels::kResetOdometry, &reset);
  lcmtypes::timestamp_t sync;
  sync.utime = 1234;
  lcm_.publish(channels::kTimesync, &sync);

  const auto relayed_sync = [&] {
    for (const auto& t : firmware_->decoded(MBOT_TOPIC_TIMESYNC, mbot_msg_timesync_decode)) {
      if (t.utime_us == 1234) return true;
    }
    return false;
  };
  ASSERT_TRUE(run_until([&] {
    return firmware_->count(MBOT_TOPIC_VELOCITY_CMD) == 1 && firmware_->count(MBOT_TOPIC_RESET_ODOMETRY) == 1 &&
           relayed_sync();
  }));
  const auto v = firmware_->decoded(MBOT_TOPIC_VELOCITY_CMD, mbot_msg_velocity_cmd_decode).at(0);
  EXPECT_EQ(v.utime_us, 77);
  EXPECT_FLOAT_EQ(v.trans_v_mps, 0.3f);
  EXPECT_FLOAT_EQ(v.angular_v_radps, -1.2f);
  const auto r = firmware_->decoded(MBOT_TOPIC_RESET_ODOMETRY, mbot_msg_reset_odometry_decode).at(0);
  EXPECT_FLOAT_EQ(r.x_m, 1.0f);
  EXPECT_FLOAT_EQ(r.y_m, 2.0f);
  EXPECT_FLOAT_EQ(r.theta_rad, -3.0f);

  // A non-finite command is refused by the encoder, never sent.
  cmd.trans_v = std::nanf("");
  lcm_.publish(channels::kMotorCommand, &cmd);
  ASSERT_TRUE(run_until([&] { return stats().tx_refused == 1; }));
  EXPECT_EQ(firmware_->count(MBOT_TOPIC_VELOCITY_CMD), 1u);
}

TEST_F(Bridge, SendsItsOwnTimeSyncOnConnectAndPeriodically) {
  const int64_t before_us = wall_clock_utime_us();
  start(20ms);
  ASSERT_TRUE(run_until([&] { return firmware_->count(MBOT_TOPIC_TIMESYNC) >= 4; }));
  const int64_t after_us = wall_clock_utime_us();
  const auto syncs = firmware_->decoded(MBOT_TOPIC_TIMESYNC, mbot_msg_timesync_decode);
  ASSERT_GE(syncs.size(), 4u);
  for (size_t k = 0; k < syncs.size(); ++k) {
    // Host clock plus the frame's wire time (16 bytes at 115200 baud: 1.4 ms).
    EXPECT_GE(syncs[k].utime_us, before_us);
    EXPECT_LE(syncs[k].utime_us, after_us + 2000);
    if (k > 0) {
      EXPECT_GT(syncs[k].utime_us, syncs[k - 1].utime_us);
    }
  }
}

TEST_F(Bridge, BootBannerTriggersATimeSyncAndIsLogged) {
  start(0ms);  // no periodic syncs: only the one on connect, then one per banner
  ASSERT_TRUE(run_until([&] { return firmware_->count(MBOT_TOPIC_TIMESYNC) == 1; }));
  mbot_msg_boot_banner_t banner{};
  banner.protocol_version = MBOT_PROTOCOL_VERSION;
  banner.fw_version_major = 2;
  std::strcpy(banner.text, "fake firmware");
  firmware_->send(MBOT_TOPIC_BOOT_BANNER, banner, mbot_msg_boot_banner_encode);
  ASSERT_TRUE(run_until([&] { return firmware_->count(MBOT_TOPIC_TIMESYNC) == 2; }));
  bool logged = false;
  for (const auto& line : log_) logged = logged || line.find("fake firmware") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST_F(Bridge, GarbageAndBadFramesAreCountedAndTheFlowGoesOn) {
  start();
  const uint16_t odo = MBOT_TOPIC_ODOMETRY;
  std::vector<uint8_t> payload(MBOT_MSG_ODOMETRY_BYTES);
  const auto good_frame = [&](int k) {
    const auto m = odometry(1000 + k, static_cast<float>(k));
    mbot_msg_odometry_encode(&m, payload.data(), payload.size());
    std::vector<uint8_t> f(MBOT_FRAME_BYTES(payload.size()));
    mbot_frame_encode(odo, payload.data(), payload.size(), f.data(), f.size());
    return f;
  };
  const std::vector<uint8_t> garbage = {0x00, 0x13, 0xFE, 0x7F, 0x80, 0x01};
  const size_t kGood = 20;
  for (size_t k = 0; k < kGood; ++k) {
    firmware_->write(good_frame(static_cast<int>(k)));
    switch (k) {
      case 1: firmware_->write(garbage); break;
      case 3: {
        auto bad = good_frame(99);
        bad[4] ^= 0x10;  // length checksum
        firmware_->write(bad);
        break;
      }
      case 5: {
        auto bad = good_frame(99);
        bad[12] ^= 0x01;  // a payload byte: payload checksum
        firmware_->write(bad);
        break;
      }
      case 7: {
        const uint8_t len[2] = {0xFF, 0xFF};  // 65535 bytes
        firmware_->write({0xFF, 0xFE, len[0], len[1], mbot_frame_checksum(len, 2)});
        break;
      }
      case 9: firmware_->send_frame(4321, {1, 2, 3}); break;                    // unknown topic
      case 11: firmware_->send_frame(MBOT_TOPIC_VELOCITY_CMD, payload); break;  // wrong way
      case 13: firmware_->send_frame(odo, std::vector<uint8_t>(7, 0)); break;   // wrong length
      default: break;
    }
  }
  ASSERT_TRUE(run_until([&] { return rec_.odometry.size() == kGood; }));
  for (size_t k = 0; k < kGood; ++k) EXPECT_EQ(rec_.odometry[k].utime, 1000 + static_cast<int64_t>(k));
  const LinkStats& s = stats();
  EXPECT_EQ(s.parser.bad_length_checksum, 1u);
  EXPECT_EQ(s.parser.bad_payload_checksum, 1u);
  EXPECT_EQ(s.parser.oversize, 1u);
  EXPECT_EQ(s.parser.unknown_topic, 1u);
  EXPECT_EQ(s.unexpected_topic, 1u);
  EXPECT_EQ(s.topics.at(odo).decode_failures, 1u);
  EXPECT_EQ(s.topics.at(odo).rx_frames, kGood + 1);
  EXPECT_GE(s.parser.skipped_bytes, garbage.size() + 2 * good_frame(0).size() + 5);
  EXPECT_EQ(s.connects, 1u);
}

TEST_F(Bridge, ReconnectsAfterUnplugAndReplug) {
  start();
  firmware_->send(MBOT_TOPIC_ODOMETRY, odometry(1, 1.0f), mbot_msg_odometry_encode);
  ASSERT_TRUE(run_until([&] { return rec_.odometry.size() == 1; }));

  // Unplug in the middle of a frame: the half frame must not spoil the next session.
  const auto half = [] {
    std::vector<uint8_t> f(MBOT_FRAME_BYTES(MBOT_MSG_ODOMETRY_BYTES));
    const auto m = odometry(2, 2.0f);
    uint8_t p[MBOT_MSG_ODOMETRY_BYTES];
    mbot_msg_odometry_encode(&m, p, sizeof p);
    mbot_frame_encode(MBOT_TOPIC_ODOMETRY, p, sizeof p, f.data(), f.size());
    f.resize(f.size() / 2);
    return f;
  }();
  firmware_->write(half);
  ASSERT_TRUE(run_until([&] { return stats().rx_bytes >= 28u + half.size(); }));
  firmware_->unplug();
  ASSERT_TRUE(run_until([&] { return !node_->link().connected(); }));
  EXPECT_EQ(stats().disconnects, 1u);

  // While unplugged, commands are dropped, not queued for later.
  lcmtypes::mbot_motor_command_t cmd;
  cmd.utime = 5;
  cmd.trans_v = 0.1f;
  cmd.angular_v = 0.0f;
  lcm_.publish(channels::kMotorCommand, &cmd);
  ASSERT_TRUE(run_until([&] { return stats().tx_dropped >= 1; }));

  firmware_ = std::make_unique<FakeFirmware>(device_);  // plugged back in, a new pty behind the path
  ASSERT_TRUE(run_until([&] { return node_->link().connected(); }));
  EXPECT_EQ(stats().connects, 2u);
  EXPECT_EQ(stats().reconnects(), 1u);

  firmware_->send(MBOT_TOPIC_ODOMETRY, odometry(3, 3.0f), mbot_msg_odometry_encode);
  cmd.utime = 6;
  lcm_.publish(channels::kMotorCommand, &cmd);
  ASSERT_TRUE(run_until([&] {
    return rec_.odometry.size() == 2 && firmware_->count(MBOT_TOPIC_VELOCITY_CMD) == 1 &&
           firmware_->count(MBOT_TOPIC_TIMESYNC) >= 1;
  }));
  EXPECT_EQ(rec_.odometry[1].utime, 3);
  EXPECT_EQ(firmware_->decoded(MBOT_TOPIC_VELOCITY_CMD, mbot_msg_velocity_cmd_decode).at(0).utime_us, 6);
  EXPECT_GE(stats().parser.skipped_bytes, half.size()) << "the half frame was dropped";
}

TEST_F(Bridge, KeepsRetryingWhileTheDeviceIsAbsent) {
  start();
  firmware_->unplug();
  ASSERT_TRUE(run_until([&] { return !node_->link().connected(); }));
  // Attempts go on (with capped backoff); "cannot open" is logged once per outage, not per try.
  ASSERT_TRUE(run_until([&] { return stats().open_failures >= 5; }));
  size_t cannot_open = 0;
  for (const auto& line : log_) cannot_open += line.find("cannot open") != std::string::npos;
  EXPECT_EQ(cannot_open, 1u);
  firmware_ = std::make_unique<FakeFirmware>(device_);
  ASSERT_TRUE(run_until([&] { return node_->link().connected(); }));
}

}  // namespace
}  // namespace botlab::bridge
