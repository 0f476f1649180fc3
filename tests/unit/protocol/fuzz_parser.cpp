// libFuzzer target: any byte string, fed to the parser (all at once, byte by byte and in
// chunks) must keep every promise check_parser_promises checks, and read as a payload by each
// decoder must either be refused or re-encode to the same bytes. A broken promise aborts.
#include <cstdio>
#include <cstdlib>

#include "mbot_protocol/topics.h"
#include "protocol_test_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string broken = mbot_test::check_parser_promises(data, size);
  if (!broken.empty()) {
    std::fprintf(stderr, "parser promise broken: %s\n", broken.c_str());
    std::abort();
  }
  const mbot_test::Bytes payload(data, data + size);
  for (uint16_t topic : {MBOT_TOPIC_TIMESYNC, MBOT_TOPIC_ODOMETRY, MBOT_TOPIC_RESET_ODOMETRY, MBOT_TOPIC_VELOCITY_CMD,
                         MBOT_TOPIC_IMU, MBOT_TOPIC_ENCODERS, MBOT_TOPIC_WHEEL_DUTY_CMD, MBOT_TOPIC_WHEEL_SPEED_CMD,
                         MBOT_TOPIC_CALIB_REQUEST, MBOT_TOPIC_CALIB_DATA, MBOT_TOPIC_CALIB_WRITE, MBOT_TOPIC_CALIB_RUN,
                         MBOT_TOPIC_STATUS, MBOT_TOPIC_BOOT_BANNER}) {
    const auto again = mbot_test::reencode_payload(topic, payload);
    if (again && *again != payload) {
      std::fprintf(stderr, "%s payload re-encodes differently\n", mbot_topic_name(topic));
      std::abort();
    }
  }
  return 0;
}
