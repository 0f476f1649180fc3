// The firmware's text console (mbot_app/console.h) and its re-announcement to a host that opens
// the link late (mbot_fw_announce), on the fake board and a simulated clock.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fake_board.hpp"
#include "mbot_app/bhi160b.h"
#include "mbot_app/console.h"
#include "mbot_app/firmware.h"
#include "mbot_protocol/frame.h"
#include "mbot_protocol/parser.h"
#include "mbot_protocol/topics.h"

namespace {

constexpr uint32_t kPeriodUs = 10000u;

class ConsoleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    board() = FakeBoard{};
    const mbot_drive_config_t config = mbot_drive_default_config();
    board().left.enc = config.left_encoder;
    board().right.enc = config.right_encoder;
  }
  std::string boot(bool imu = true, uint8_t kind = MBOT_IMU_KIND_ICM20948, uint8_t load = MBOT_IMU_LOAD_OK) {
    if (!imu && kind == MBOT_IMU_KIND_ICM20948) kind = MBOT_IMU_KIND_NONE;
    const mbot_fw_boot_info_t info = {kPeriodUs, 125000000u, imu, kind, load};
    EXPECT_TRUE(mbot_fw_boot(&fw_, &info, now_us_));
    char text[1024];
    const size_t n = mbot_console_boot(&console_, &fw_, now_us_, text, sizeof text);
    EXPECT_EQ(n, std::string(text).size());
    return text;
  }
  std::string step(uint64_t us) {  // runs the loop for us, collecting console lines as main.c does
    std::string out;
    const uint64_t end = now_us_ + us;
    while (now_us_ < end) {
      now_us_ += kPeriodUs;
      board().advance(kPeriodUs * 1e-6f);
      mbot_fw_loop(&fw_, now_us_);
      char text[512];
      mbot_console_update(&console_, &fw_, &link_, now_us_, text, sizeof text);
      out += text;
    }
    return out;
  }
  void send_velocity(float v) {
    const mbot_msg_velocity_cmd_t m = {0, v, 0.0f};
    uint8_t payload[64];
    const size_t len = mbot_msg_velocity_cmd_encode(&m, payload, sizeof payload);
    uint8_t frame[80];
    const size_t n = mbot_frame_encode(MBOT_TOPIC_VELOCITY_CMD, payload, len, frame, sizeof frame);
    mbot_fw_receive(&fw_, frame, n, now_us_);
  }

  static mbot_firmware_t fw_;
  mbot_console_t console_{};
  mbot_console_link_t link_{0u, 0u, 0u, 0u};
  uint64_t now_us_ = 1000u;
};
mbot_firmware_t ConsoleTest::fw_;

TEST_F(ConsoleTest, BootTextNamesFirmwareCalibrationAndDevices) {
  const std::string text = boot();
  EXPECT_NE(text.find("mbot-botlab"), std::string::npos) << text;
  EXPECT_NE(text.find("firmware 0.1.0, protocol 2"), std::string::npos) << text;
  EXPECT_NE(text.find("calibration: not valid (blank"), std::string::npos) << text;
  EXPECT_NE(text.find("imu: present (ICM-20948)"), std::string::npos) << text;
  EXPECT_EQ(text.find("fault"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("\r\n"), std::string::npos) << "CRLF lines for terminals";
}

TEST_F(ConsoleTest, BootTextReportsMissingImuAndFram) {
  board().storage_ok = false;
  const std::string text = boot(false);
  EXPECT_NE(text.find("fault: imu missing"), std::string::npos) << text;
  EXPECT_NE(text.find("fault: fram missing"), std::string::npos) << text;
}

TEST_F(ConsoleTest, BootTextSaysWhichImuAndWhyABhi160bIsNotLoaded) {
  EXPECT_NE(boot(true, MBOT_IMU_KIND_BHI160B).find("imu: present (BHI160B, patch loaded)"), std::string::npos);
  const std::string text = boot(false, MBOT_IMU_KIND_BHI160B, MBOT_BHI160B_NO_PATCH);
  EXPECT_NE(text.find("fault: imu not loaded: BHI160B, no patch in this build"), std::string::npos) << text;
  EXPECT_EQ(text.find("imu missing"), std::string::npos) << text;
}

TEST_F(ConsoleTest, BootTextThatDoesNotFitIsNotCut) {
  const mbot_fw_boot_info_t info = {kPeriodUs, 125000000u, true, MBOT_IMU_KIND_ICM20948, MBOT_IMU_LOAD_OK};
  ASSERT_TRUE(mbot_fw_boot(&fw_, &info, now_us_));
  char text[40];
  EXPECT_EQ(mbot_console_boot(&console_, &fw_, now_us_, text, sizeof text), 0u);
  EXPECT_STREQ(text, "");
}

TEST_F(ConsoleTest, ATimeoutIsReportedOnceAtTheNextCheck) {
  boot();
  EXPECT_EQ(step(900000u), "") << "nothing to report, and nothing before the first check";
  send_velocity(0.2f);
  const std::string lines = step(1100000u);
  EXPECT_NE(lines.find("fault: command timeouts (motors stopped) +1 (total 1)"), std::string::npos) << lines;
  EXPECT_EQ(step(2000000u), "") << "reported once";
}

TEST_F(ConsoleTest, LinkDropsAndFrameErrorsAreCounted) {
  boot();
  link_.tx_dropped_full = 5u;
  link_.rx_paused = 2u;
  const uint8_t garbage[] = {0xFF, 0xFE, 0x10, 0x00, 0x00};  // wrong length checksum
  mbot_fw_receive(&fw_, garbage, sizeof garbage, now_us_);
  const std::string lines = step(1000000u);
  EXPECT_NE(lines.find("fault: frames dropped, host link full +5 (total 5)"), std::string::npos) << lines;
  EXPECT_NE(lines.find("fault: frame errors from the host +1 (total 1)"), std::string::npos) << lines;
  EXPECT_NE(lines.find("note: host input paused by flow control, nothing lost +2 (total 2)"), std::string::npos)
      << lines;
}

TEST_F(ConsoleTest, AnnounceRepeatsTheBootFramesInOrder) {
  boot();
  step(50000u);
  board().link.clear();
  mbot_fw_announce(&fw_, now_us_);
  static mbot_parser_t parser;
  mbot_parser_init(&parser);
  std::vector<uint16_t> topics;
  const uint8_t* p = board().link.data();
  size_t n = board().link.size();
  size_t used = 0;
  mbot_frame_view_t f;
  while (mbot_parser_feed(&parser, p, n, &used, &f)) {
    p += used;
    n -= used;
    topics.push_back(f.topic);
  }
  EXPECT_EQ(topics, (std::vector<uint16_t>{MBOT_TOPIC_BOOT_BANNER, MBOT_TOPIC_CALIB_DATA, MBOT_TOPIC_STATUS}));
}

}  // namespace
