// mbot_compat on logs recorded from the simulator, checked field by field: a BotLab run
// translated to the current MBot's messages, a "stock MBot" log made from that (only the current
// set's messages, the lidar's angles counter-clockwise as the current driver writes them), and
// that log translated back, which must give BotLab's messages again and replay in slam --log and
// botlab-log.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "stock_log.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"

namespace botlab {
namespace {

namespace fs = std::filesystem;
using test::run_command;

template <class M>
bool is(const LogEvent& e) {
  return read_fingerprint(e.data) == static_cast<uint64_t>(M::getHash());
}

// The events of one channel and type, in file order.
template <class M>
std::vector<std::pair<LogEvent, M>> events_of(const std::vector<LogEvent>& log, const std::string& channel) {
  std::vector<std::pair<LogEvent, M>> out;
  for (const LogEvent& e : log) {
    if (e.channel != channel || !is<M>(e)) continue;
    const auto m = decode_message<M>(e.data);
    EXPECT_TRUE(m) << channel << " event " << e.event_number << " does not decode";
    if (m) out.emplace_back(e, *m);
  }
  return out;
}

std::vector<LogEvent> bytes_of(const std::vector<LogEvent>& log, const std::string& channel, uint64_t fingerprint) {
  std::vector<LogEvent> out;
  for (const LogEvent& e : log) {
    if (e.channel == channel && read_fingerprint(e.data) == fingerprint) out.push_back(e);
  }
  return out;
}

class MbotCompatLogs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::scratch_dir("mbot_compat_logs");
    const std::string world = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
    sim_log_ = (dir_ / "sim.log").string();
    const auto sim = run_command(
        BOTLAB_SIM_EXE,
        "--world '" + world + "' --start 0,0,0 --duration 16 --seed 3 --script square --out '" + sim_log_ + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    mbot_log_ = (dir_ / "mbot.log").string();
    const auto to_mbot = run_command(BOTLAB_COMPAT_EXE, "--log '" + sim_log_ + "' --to mbot --out '" + mbot_log_ + "'");
    ASSERT_EQ(to_mbot.exit_code, 0) << to_mbot.output;

    stock_log_ = (dir_ / "stock.log").string();
    test::write_stock_log(mbot_log_, stock_log_, true);
    back_log_ = (dir_ / "back.log").string();
    const auto to_botlab =
        run_command(BOTLAB_COMPAT_EXE, "--log '" + stock_log_ + "' --to botlab --out '" + back_log_ + "'");
    ASSERT_EQ(to_botlab.exit_code, 0) << to_botlab.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static std::string sim_log_, mbot_log_, stock_log_, back_log_;
};

fs::path MbotCompatLogs::dir_;
std::string MbotCompatLogs::sim_log_, MbotCompatLogs::mbot_log_, MbotCompatLogs::stock_log_, MbotCompatLogs::back_log_;

TEST_F(MbotCompatLogs, BotlabToCurrentFieldByField) {
  const std::vector<LogEvent> log = read_log_file(mbot_log_);
  // Odometry: the same bytes under the other name, one for one.
  const auto odometry = bytes_of(log, "ODOMETRY", static_cast<uint64_t>(lcmtypes::pose_xyt_t::getHash()));
  const auto mbot_odometry = bytes_of(log, "MBOT_ODOMETRY", static_cast<uint64_t>(lcmtypes::pose_xyt_t::getHash()));
  ASSERT_GT(odometry.size(), 1000u);
  ASSERT_EQ(odometry.size(), mbot_odometry.size());
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    EXPECT_EQ(odometry[i].data, mbot_odometry[i].data);
    EXPECT_EQ(odometry[i].timestamp_us, mbot_odometry[i].timestamp_us);
  }
  // IMU: gyro deg/s -> rad/s, angles copied, a unit quaternion for them.
  const auto imu = events_of<lcmtypes::mbot_imu_t>(log, "MBOT_IMU");
  const auto mbot_imu = events_of<mbot_lcm_msgs::mbot_imu_t>(log, "MBOT_IMU");
  ASSERT_GT(imu.size(), 1000u);
  ASSERT_EQ(imu.size(), mbot_imu.size());
  double max_gyro = 0;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const auto& b = imu[i].second;
    const auto& m = mbot_imu[i].second;
    EXPECT_EQ(m.utime, b.utime);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(m.gyro[k], b.gyro[k] * kPi / 180.0, 1e-6 + 1e-6 * std::abs(m.gyro[k]));
      EXPECT_EQ(m.accel[k], b.accel[k]);
      EXPECT_EQ(m.angles_rpy[k], b.tb_angles[k]);
    }
    const double yaw = b.tb_angles[2];
    EXPECT_NEAR(m.angles_quat[0], std::abs(std::cos(yaw / 2)), 1e-6);
    EXPECT_NEAR(std::abs(m.angles_quat[3]), std::abs(std::sin(yaw / 2)), 1e-6);
    max_gyro = std::max(max_gyro, std::abs(static_cast<double>(m.gyro[2])));
  }
  EXPECT_GT(max_gyro, 0.3) << "the square's turns should show in the gyro [rad/s]";
  // Encoders: left = slot 0, right mirrored into slot 1, delta_time from the utimes.
  const auto enc = events_of<lcmtypes::mbot_encoder_t>(log, "MBOT_ENCODERS");
  const auto mbot_enc = events_of<mbot_lcm_msgs::mbot_encoders_t>(log, "MBOT_ENCODERS");
  ASSERT_EQ(enc.size(), mbot_enc.size());
  ASSERT_GT(enc.size(), 1000u);
  for (std::size_t i = 0; i < enc.size(); ++i) {
    const auto& b = enc[i].second;
    const auto& m = mbot_enc[i].second;
    EXPECT_EQ(m.ticks[0], b.leftticks);
    EXPECT_EQ(m.ticks[1], -b.rightticks);
    EXPECT_EQ(m.ticks[2], 0);
    EXPECT_EQ(m.delta_ticks[0], b.left_delta);
    EXPECT_EQ(m.delta_ticks[1], -b.right_delta);
    EXPECT_EQ(m.delta_time, i == 0 ? 0 : b.utime - enc[i - 1].second.utime);
  }
  EXPECT_GT(enc.back().second.leftticks, 1000) << "the robot drove forward";
  // Velocity commands: same units, vy 0.
  const auto cmd = events_of<lcmtypes::mbot_motor_command_t>(log, "MBOT_MOTOR_COMMAND");
  const auto vel = events_of<mbot_lcm_msgs::twist2D_t>(log, "MBOT_VEL_CMD");
  ASSERT_EQ(cmd.size(), vel.size());
  ASSERT_GT(cmd.size(), 100u);
  for (std::size_t i = 0; i < cmd.size(); ++i) {
    EXPECT_EQ(vel[i].second.utime, cmd[i].second.utime);
    EXPECT_EQ(vel[i].second.vx, cmd[i].second.trans_v);
    EXPECT_EQ(vel[i].second.vy, 0.0f);
    EXPECT_EQ(vel[i].second.wz, cmd[i].second.angular_v);
  }
}

TEST_F(MbotCompatLogs, AStockLogTranslatedBackGivesTheBotlabMessagesAgain) {
  const std::vector<LogEvent> sim = read_log_file(sim_log_);
  const std::vector<LogEvent> back = read_log_file(back_log_);
  const uint64_t pose_fp = static_cast<uint64_t>(lcmtypes::pose_xyt_t::getHash());
  const auto odometry_in = bytes_of(sim, "ODOMETRY", pose_fp);
  const auto odometry_back = bytes_of(back, "ODOMETRY", pose_fp);
  ASSERT_EQ(odometry_in.size(), odometry_back.size());
  for (std::size_t i = 0; i < odometry_in.size(); ++i) EXPECT_EQ(odometry_in[i].data, odometry_back[i].data);

  const uint64_t cmd_fp = static_cast<uint64_t>(lcmtypes::mbot_motor_command_t::getHash());
  const auto cmd_in = bytes_of(sim, "MBOT_MOTOR_COMMAND", cmd_fp);
  const auto cmd_back = bytes_of(back, "MBOT_MOTOR_COMMAND", cmd_fp);
  ASSERT_EQ(cmd_in.size(), cmd_back.size());
  for (std::size_t i = 0; i < cmd_in.size(); ++i) EXPECT_EQ(cmd_in[i].data, cmd_back[i].data);

  const uint64_t enc_fp = static_cast<uint64_t>(lcmtypes::mbot_encoder_t::getHash());
  const auto enc_in = bytes_of(sim, "MBOT_ENCODERS", enc_fp);
  const auto enc_back = bytes_of(back, "MBOT_ENCODERS", enc_fp);
  ASSERT_EQ(enc_in.size(), enc_back.size());
  for (std::size_t i = 0; i < enc_in.size(); ++i) EXPECT_EQ(enc_in[i].data, enc_back[i].data) << "encoder event " << i;

  const auto imu_in = events_of<lcmtypes::mbot_imu_t>(sim, "MBOT_IMU");
  const auto imu_back = events_of<lcmtypes::mbot_imu_t>(back, "MBOT_IMU");
  ASSERT_EQ(imu_in.size(), imu_back.size());
  for (std::size_t i = 0; i < imu_in.size(); ++i) {
    const auto& a = imu_in[i].second;
    const auto& b = imu_back[i].second;
    EXPECT_EQ(a.utime, b.utime);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b.gyro[k], a.gyro[k], 1e-4 + 1e-6 * std::abs(a.gyro[k]));  // deg/s after rad/s and back
      EXPECT_EQ(b.accel[k], a.accel[k]);
      EXPECT_NEAR(angle_diff(b.tb_angles[k], a.tb_angles[k]), 0.0, 1e-5);  // via the quaternion
    }
  }
}

TEST_F(MbotCompatLogs, TheTranslatedStockLogReplaysInSlamBotguiAndBotlabLog) {
  // slam on the translated stock log, told that its lidar is counter-clockwise, against slam on
  // the simulator's own log: both end near the truth.
  auto final_error_m = [&](const std::string& in, const std::string& extra) -> double {
    const std::string out = (dir_ / (fs::path(in).stem().string() + "_slam.log")).string();
    const auto r =
        run_command(BOTLAB_SLAM_EXE, "--log '" + in + "' --grid-world --seed 1 --out '" + out + "' " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto log = read_log_file(out);
    const auto slam = events_of<lcmtypes::pose_xyt_t>(log, "SLAM_POSE");
    const auto truth = events_of<lcmtypes::pose_xyt_t>(log, "TRUE_POSE");
    if (slam.size() < 50 || truth.empty()) {
      ADD_FAILURE() << "slam wrote " << slam.size() << " poses";
      return 1e9;
    }
    // The truth at the last SLAM pose's time.
    const auto& s = slam.back().second;
    const lcmtypes::pose_xyt_t* t = nullptr;
    for (const auto& [e, p] : truth) {
      if (p.utime <= s.utime) t = &p;
    }
    if (!t) return 1e9;
    return std::hypot(s.x - t->x, s.y - t->y);
  };
  const double original = final_error_m(sim_log_, "");
  const double translated = final_error_m(back_log_, "--lidar-convention counterclockwise");
  std::printf("final SLAM_POSE error vs TRUE_POSE: simulator log %.4f m, translated stock log %.4f m\n", original,
              translated);
  EXPECT_LT(original, 0.05);
  EXPECT_LT(translated, 0.05);
  // Read with the wrong convention the mirrored scans do not fit the odometry: worse.
  const double wrong = final_error_m(back_log_, "--lidar-convention clockwise");
  std::printf("same log read as clockwise: %.4f m\n", wrong);
  EXPECT_GT(wrong, 0.2) << "mirrored scans read the wrong way round should not fit";

  // botgui draws slam's output of it (map, poses, the counter-clockwise scans) headless.
  const std::string png = (dir_ / "back_slam.png").string();
  const auto gui = run_command(BOTLAB_GUI_EXE, "--log '" + (dir_ / "back_slam.log").string() + "' --png '" + png +
                                                   "' --lidar-convention counterclockwise");
  EXPECT_EQ(gui.exit_code, 0) << gui.output;
  EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 1000) << gui.output;

  const auto info = run_command(BOTLAB_LOG_EXE, "info '" + stock_log_ + "'");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("mbot_lcm_msgs.mbot_imu_t"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("mbot_lcm_msgs.mbot_encoders_t"), std::string::npos) << info.output;
  EXPECT_EQ(info.output.find("unknown 0x"), std::string::npos) << info.output;
}

}  // namespace
}  // namespace botlab
