// The portable firmware (mbot_app/firmware.h) on a fake board and a simulated clock: boot
// messages, calibration load / write / run, command watchdog, and a link full of garbage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "fake_board.hpp"
#include "mbot_app/calib_record.h"
#include "mbot_app/firmware.h"
#include "mbot_protocol/frame.h"
#include "mbot_protocol/parser.h"
#include "mbot_protocol/topics.h"

namespace {

constexpr uint32_t kPeriodUs = 10000u;
constexpr uint32_t kCpuHz = 125000000u;

struct Frame {
  uint16_t topic;
  std::vector<uint8_t> payload;
};

std::vector<Frame> frames_of(const std::vector<uint8_t>& bytes) {
  static mbot_parser_t parser;  // large; one is enough
  mbot_parser_init(&parser);
  std::vector<Frame> out;
  const uint8_t* p = bytes.data();
  size_t n = bytes.size();
  size_t used = 0;
  mbot_frame_view_t f;
  while (mbot_parser_feed(&parser, p, n, &used, &f)) {
    p += used;
    n -= used;
    out.push_back({f.topic, std::vector<uint8_t>(f.payload, f.payload + f.payload_len)});
  }
  EXPECT_EQ(parser.stats.skipped_bytes, 0u) << "the firmware sent bytes outside frames";
  return out;
}

template <typename Encode, typename Msg>
std::vector<uint8_t> frame_of(uint16_t topic, Encode encode, const Msg& msg) {
  uint8_t payload[MBOT_MSG_MAX_PAYLOAD_BYTES];
  const size_t len = encode(&msg, payload, sizeof payload);
  EXPECT_GT(len, 0u);
  std::vector<uint8_t> out(MBOT_FRAME_BYTES(len));
  EXPECT_EQ(mbot_frame_encode(topic, payload, len, out.data(), out.size()), out.size());
  return out;
}

class FirmwareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    board() = FakeBoard{};
    const mbot_drive_config_t config = mbot_drive_default_config();
    board().left.enc = config.left_encoder;
    board().right.enc = config.right_encoder;
  }

  void boot(bool imu = true, uint8_t kind = MBOT_IMU_KIND_ICM20948, uint8_t load = MBOT_IMU_LOAD_OK) {
    if (!imu && kind == MBOT_IMU_KIND_ICM20948) kind = MBOT_IMU_KIND_NONE;
    const mbot_fw_boot_info_t info = {kPeriodUs, kCpuHz, imu, kind, load};
    ASSERT_TRUE(mbot_fw_boot(&fw_, &info, now_us_));
  }
  void send(const std::vector<uint8_t>& bytes) { mbot_fw_receive(&fw_, bytes.data(), bytes.size(), now_us_); }
  void run_for(uint64_t duration_us) {
    const uint64_t end = now_us_ + duration_us;
    while (now_us_ < end) {
      now_us_ += kPeriodUs;
      board().advance(kPeriodUs * 1e-6f);
      mbot_fw_loop(&fw_, now_us_);
      mbot_fw_note_loop_cycles(&fw_, 1000u);
    }
  }
  std::vector<Frame> take_frames() {
    auto f = frames_of(board().link);
    board().link.clear();
    return f;
  }
  static std::vector<Frame> of_topic(const std::vector<Frame>& frames, uint16_t topic) {
    std::vector<Frame> out;
    for (const auto& f : frames) {
      if (f.topic == topic) out.push_back(f);
    }
    return out;
  }
  std::vector<uint8_t> velocity(float v, float w) {
    const mbot_msg_velocity_cmd_t m = {0, v, w};
    return frame_of(MBOT_TOPIC_VELOCITY_CMD, mbot_msg_velocity_cmd_encode, m);
  }

  static mbot_firmware_t fw_;  // ~2 KiB of parser buffer and sweep samples: keep off the stack
  uint64_t now_us_ = 1000u;
};
mbot_firmware_t FirmwareTest::fw_;

TEST_F(FirmwareTest, BootsWithBannerCalibrationAndStatusAndBlankStorageMeansFeedbackOnly) {
  boot();
  const auto frames = take_frames();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].topic, MBOT_TOPIC_BOOT_BANNER);
  EXPECT_EQ(frames[1].topic, MBOT_TOPIC_CALIB_DATA);
  EXPECT_EQ(frames[2].topic, MBOT_TOPIC_STATUS);
  mbot_msg_boot_banner_t banner;
  ASSERT_EQ(mbot_msg_boot_banner_decode(frames[0].payload.data(), frames[0].payload.size(), &banner), MBOT_PROTO_OK);
  EXPECT_EQ(banner.protocol_version, MBOT_PROTOCOL_VERSION);
  EXPECT_STREQ(banner.text, "mbot-botlab 0.1.0 rp2040");
  mbot_msg_status_t status;
  ASSERT_EQ(mbot_msg_status_decode(frames[2].payload.data(), frames[2].payload.size(), &status), MBOT_PROTO_OK);
  EXPECT_FALSE(status.calib_valid);
  EXPECT_EQ(status.calib_source, MBOT_CALIB_SOURCE_DEFAULTS);
  EXPECT_EQ(status.loop_period_us, kPeriodUs);
  EXPECT_EQ(fw_.calib_status, MBOT_CALIB_BLANK);
  EXPECT_EQ(fw_.drive.wheel_mode, MBOT_WHEEL_MODE_PD_ONLY);
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_CALIB_INVALID);
  EXPECT_EQ(board().left_duty, 0.0f);
}

TEST_F(FirmwareTest, AStoredCalibrationIsLoadedAtBoot) {
  mbot_calibration_t c = mbot_calibration_default();
  c.left.forward.slope = 1.1f;
  mbot_calib_record_encode(&c, board().storage.data() + MBOT_CALIB_RECORD_FRAM_ADDR);
  boot();
  EXPECT_TRUE(fw_.calib_valid);
  EXPECT_EQ(fw_.drive.wheel_mode, MBOT_WHEEL_MODE_FF_PD);
  EXPECT_FLOAT_EQ(fw_.calib.left.forward.slope, 1.1f);
  const mbot_msg_status_t s = mbot_fw_status(&fw_, now_us_);
  EXPECT_EQ(s.calib_source, MBOT_CALIB_SOURCE_STORED);
}

TEST_F(FirmwareTest, ADamagedRecordOrMissingStorageFallsBackWithItsReason) {
  mbot_calibration_t c = mbot_calibration_default();
  mbot_calib_record_encode(&c, board().storage.data());
  board().storage[20] ^= 1u;
  boot();
  EXPECT_EQ(fw_.calib_status, MBOT_CALIB_BAD_CRC);
  EXPECT_FALSE(fw_.calib_valid);
  board().storage_ok = false;
  boot();
  EXPECT_EQ(fw_.calib_status, MBOT_CALIB_NO_DEVICE);
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_FRAM_MISSING);
}

TEST_F(FirmwareTest, VelocityCommandsDriveAndTheWatchdogStopsTheMotors) {
  boot();
  take_frames();
  for (int i = 0; i < 100; ++i) {
    send(velocity(0.25f, 0.0f));
    run_for(kPeriodUs);
  }
  EXPECT_GT(board().left_duty, 0.0f);
  EXPECT_GT(board().right_duty, 0.0f);
  const auto frames = take_frames();
  const auto odo = of_topic(frames, MBOT_TOPIC_ODOMETRY);
  ASSERT_EQ(odo.size(), 100u);
  mbot_msg_odometry_t last;
  ASSERT_EQ(mbot_msg_odometry_decode(odo.back().payload.data(), odo.back().payload.size(), &last), MBOT_PROTO_OK);
  EXPECT_GT(last.x_m, 0.05f);
  EXPECT_EQ(of_topic(frames, MBOT_TOPIC_ENCODERS).size(), 100u);
  EXPECT_EQ(of_topic(frames, MBOT_TOPIC_IMU).size(), 100u);
  EXPECT_EQ(of_topic(frames, MBOT_TOPIC_STATUS).size(), 1u);  // 1 Hz, the first 1 s after boot
  run_for(600000u);
  EXPECT_EQ(board().left_duty, 0.0f);
  EXPECT_EQ(board().right_duty, 0.0f);
  EXPECT_EQ(mbot_fw_status(&fw_, now_us_).command_timeouts, 1u);
}

TEST_F(FirmwareTest, GarbageOnTheLinkIsCountedAndFramesAroundItStillWork) {
  boot();
  std::vector<uint8_t> bytes = {0x00, 0xFF, 0x13, 0xFF, 0xFE, 0x05, 0x00, 0x00, 0x42};
  const auto cmd = velocity(0.2f, 0.0f);
  bytes.insert(bytes.end(), cmd.begin(), cmd.end());
  auto corrupt = cmd;
  corrupt.back() ^= 0x55u;  // payload checksum
  bytes.insert(bytes.end(), corrupt.begin(), corrupt.end());
  // A well-formed frame whose 2-byte payload is too short for a velocity command.
  std::vector<uint8_t> short_payload = {0xFF, 0xFE, 0x02, 0x00, 0xFD, 0xD6, 0x00, 0x01, 0x02, 0};
  short_payload.back() = mbot_frame_checksum(short_payload.data() + 5, 4);
  bytes.insert(bytes.end(), short_payload.begin(), short_payload.end());
  send(bytes);
  run_for(kPeriodUs);
  EXPECT_EQ(fw_.drive.command, MBOT_DRIVE_CMD_BODY_VEL);
  const mbot_msg_status_t s = mbot_fw_status(&fw_, now_us_);
  EXPECT_GT(s.rx.skipped_bytes, 0u);
  EXPECT_EQ(s.rx.bad_payload_checksum, 1u);
  EXPECT_EQ(s.rx.decode_failures, 1u);  // the velocity frame with a 2-byte payload
}

TEST_F(FirmwareTest, ACalibrationWriteIsCheckedStoredAndUsed) {
  boot();
  take_frames();
  mbot_msg_calib_write_t w{};
  w.request_id = 7;
  w.left = {{1.0f, -0.05f}, {1.0f, 0.05f}};
  w.right = {{0.9f, -0.06f}, {0.9f, 0.06f}};
  send(frame_of(MBOT_TOPIC_CALIB_WRITE, mbot_msg_calib_write_encode, w));
  auto reply = of_topic(take_frames(), MBOT_TOPIC_CALIB_DATA);
  ASSERT_EQ(reply.size(), 1u);
  mbot_msg_calib_data_t d;
  ASSERT_EQ(mbot_msg_calib_data_decode(reply[0].payload.data(), reply[0].payload.size(), &d), MBOT_PROTO_OK);
  EXPECT_EQ(d.request_id, 7u);
  EXPECT_EQ(d.write_result, MBOT_CALIB_WRITE_ACCEPTED);
  EXPECT_EQ(d.source, MBOT_CALIB_SOURCE_STORED);
  EXPECT_EQ(d.valid_mask, MBOT_CALIB_VALID_ALL);
  EXPECT_TRUE(fw_.calib_valid);
  mbot_calibration_t stored;
  EXPECT_EQ(mbot_calib_record_decode(board().storage.data(), &stored), MBOT_CALIB_OK);
  EXPECT_FLOAT_EQ(stored.right.forward.slope, 0.9f);

  w.request_id = 8;
  w.left.forward.slope = 0.0f;  // implausible
  send(frame_of(MBOT_TOPIC_CALIB_WRITE, mbot_msg_calib_write_encode, w));
  reply = of_topic(take_frames(), MBOT_TOPIC_CALIB_DATA);
  ASSERT_EQ(reply.size(), 1u);
  ASSERT_EQ(mbot_msg_calib_data_decode(reply[0].payload.data(), reply[0].payload.size(), &d), MBOT_PROTO_OK);
  EXPECT_EQ(d.write_result, MBOT_CALIB_WRITE_REJECTED);
  EXPECT_FLOAT_EQ(fw_.calib.left.forward.slope, 1.0f);  // unchanged
}

TEST_F(FirmwareTest, CalibrationModeSweepsFitsStoresAndReports) {
  board().right.slope = 0.8f;
  boot();
  take_frames();
  const mbot_msg_calib_request_t run = {42};
  send(frame_of(MBOT_FW_TOPIC_CALIB_RUN, mbot_msg_calib_request_encode, run));
  run_for(100000u);
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_CALIB_INVALID);  // still invalid while it runs
  EXPECT_NE(board().left_duty, 0.0f);
  send(velocity(0.5f, 0.0f));  // ignored while calibrating
  EXPECT_EQ(fw_.ignored_commands, 1u);
  run_for(36000000u);  // the default sweep: 32 samples x (0.6 s settle + 0.5 s measure)
  EXPECT_EQ(board().left_duty, 0.0f);
  const auto reply = of_topic(take_frames(), MBOT_TOPIC_CALIB_DATA);
  ASSERT_EQ(reply.size(), 1u);
  mbot_msg_calib_data_t d;
  ASSERT_EQ(mbot_msg_calib_data_decode(reply[0].payload.data(), reply[0].payload.size(), &d), MBOT_PROTO_OK);
  EXPECT_EQ(d.request_id, 42u);
  EXPECT_EQ(d.write_result, MBOT_CALIB_WRITE_ACCEPTED);
  EXPECT_NEAR(d.right.forward.slope, 0.8f, 0.05f);
  EXPECT_NEAR(d.left.forward.slope, 0.95f, 0.05f);
  mbot_calibration_t stored;
  EXPECT_EQ(mbot_calib_record_decode(board().storage.data(), &stored), MBOT_CALIB_OK);
  EXPECT_EQ(fw_.drive.wheel_mode, MBOT_WHEEL_MODE_FF_PD);
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_HEARTBEAT);
}

TEST_F(FirmwareTest, ADutyCommandAbortsCalibrationMode) {
  boot();
  take_frames();
  const mbot_msg_calib_request_t run = {5};
  send(frame_of(MBOT_FW_TOPIC_CALIB_RUN, mbot_msg_calib_request_encode, run));
  run_for(500000u);
  const mbot_msg_wheel_duty_cmd_t stop = {0, 0.0f, 0.0f};
  send(frame_of(MBOT_TOPIC_WHEEL_DUTY_CMD, mbot_msg_wheel_duty_cmd_encode, stop));
  run_for(kPeriodUs);
  EXPECT_EQ(board().left_duty, 0.0f);
  const auto reply = of_topic(take_frames(), MBOT_TOPIC_CALIB_DATA);
  ASSERT_EQ(reply.size(), 1u);
  mbot_msg_calib_data_t d;
  ASSERT_EQ(mbot_msg_calib_data_decode(reply[0].payload.data(), reply[0].payload.size(), &d), MBOT_PROTO_OK);
  EXPECT_EQ(d.write_result, MBOT_CALIB_WRITE_REJECTED);
  EXPECT_FALSE(fw_.calib_valid);
}

TEST_F(FirmwareTest, TimesyncShiftsMessageTimesAndLoopStatsAreReported) {
  boot();
  const mbot_msg_timesync_t ts = {1700000000000000};
  send(frame_of(MBOT_TOPIC_TIMESYNC, mbot_msg_timesync_encode, ts));
  take_frames();
  run_for(kPeriodUs);
  const auto odo = of_topic(take_frames(), MBOT_TOPIC_ODOMETRY);
  ASSERT_EQ(odo.size(), 1u);
  mbot_msg_odometry_t m;
  ASSERT_EQ(mbot_msg_odometry_decode(odo[0].payload.data(), odo[0].payload.size(), &m), MBOT_PROTO_OK);
  EXPECT_EQ(m.utime_us, 1700000000000000 + static_cast<int64_t>(kPeriodUs));
  mbot_fw_note_loop_cycles(&fw_, 2000000u);  // 16 ms at 125 MHz: longer than the period
  const mbot_msg_status_t s = mbot_fw_status(&fw_, now_us_);
  EXPECT_TRUE(s.time_synced);
  EXPECT_EQ(s.exec_time_max_cycles, 2000000u);
  EXPECT_EQ(s.exec_time_max_us, 16000u);
  EXPECT_EQ(s.loop_overruns, 1u);
}

TEST_F(FirmwareTest, WithoutAnImuOdometryStillRunsAndNoImuMessagesAreSent) {
  boot(false);
  take_frames();
  run_for(50000u);
  EXPECT_TRUE(of_topic(take_frames(), MBOT_TOPIC_IMU).empty());
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_IMU_MISSING);
  EXPECT_EQ(fw_.imu_errors, 0u);
  const mbot_msg_status_t s = mbot_fw_status(&fw_, now_us_);
  EXPECT_EQ(s.imu_kind, MBOT_IMU_KIND_NONE);
}

TEST_F(FirmwareTest, ABhi160bWithoutItsPatchIsReportedNotLoadedAndOdometryRuns) {
  boot(false, MBOT_IMU_KIND_BHI160B, 5);  // upload CRC mismatch
  take_frames();
  run_for(50000u);
  const auto frames = take_frames();
  EXPECT_TRUE(of_topic(frames, MBOT_TOPIC_IMU).empty());
  EXPECT_EQ(of_topic(frames, MBOT_TOPIC_ODOMETRY).size(), 5u);
  EXPECT_EQ(mbot_fw_led_code(&fw_), MBOT_LED_IMU_NOT_LOADED);
  const mbot_msg_status_t s = mbot_fw_status(&fw_, now_us_);
  EXPECT_EQ(s.imu_kind, MBOT_IMU_KIND_BHI160B);
  EXPECT_EQ(s.imu_load, 5u);
  EXPECT_EQ(fw_.imu_errors, 0u);
}

}  // namespace
