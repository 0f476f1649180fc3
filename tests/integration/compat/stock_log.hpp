#pragma once
// What a stock current MBot's lcm-logger would hold, made from a log in both message sets
// (mbot_compat --to mbot of a simulator run): only the current set's messages (and the
// simulator's TRUE_POSE, for checking), the lidar counter-clockwise as the current driver writes
// it (thetas = 2 pi - BotLab's). `keep_commands`: also MBOT_VEL_CMD (a robot stand-in that the host
// commands should leave it out).
#include <string>

#include <gtest/gtest.h>

#include "botlab/common/pose2.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"

namespace botlab::test {

inline void write_stock_log(const std::string& both_sets_log, const std::string& out, bool keep_commands) {
  const auto is = [](const LogEvent& e, int64_t hash) {
    return read_fingerprint(e.data) == static_cast<uint64_t>(hash);
  };
  LogWriter stock(out);
  for (const LogEvent& e : read_log_file(both_sets_log)) {
    const bool keep = (e.channel == "MBOT_ODOMETRY") || (e.channel == "TRUE_POSE") ||
                      (e.channel == "MBOT_IMU" && is(e, mbot_lcm_msgs::mbot_imu_t::getHash())) ||
                      (e.channel == "MBOT_ENCODERS" && is(e, mbot_lcm_msgs::mbot_encoders_t::getHash())) ||
                      (keep_commands && e.channel == "MBOT_VEL_CMD");
    if (keep) stock.write(e.timestamp_us, e.channel, e.data);
    if (e.channel == "LIDAR") {
      auto scan = decode_message<lcmtypes::lidar_t>(e.data);
      ASSERT_TRUE(scan);
      for (float& t : scan->thetas) t = static_cast<float>(2 * kPi) - t;
      stock.write_message(e.timestamp_us, e.channel, *scan);
    }
  }
}

}  // namespace botlab::test
