// mbot_compat live, both directions on one LCM: every message is translated exactly once and the
// translations coming back are dropped, so nothing loops. In process over memq://, and as
// separate programs (botlab-sim, mbot_compat, lcm-logger) over tcpq:// through a hub on
// 127.0.0.1, the recording checked field by field.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "../../support/run_command.hpp"
#include "child_process.hpp"
#include "../../support/test_paths.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lcm_node_adapter.hpp"
#include "botlab/nodes/mbot_compat_node.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"

namespace botlab {
namespace {

namespace fs = std::filesystem;

uint64_t fp(int64_t hash) { return static_cast<uint64_t>(hash); }

std::string simulate(const fs::path& dir, double duration_s, const std::string& extra = "") {
  const std::string log = (dir / "sim.log").string();
  const std::string world = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
  const auto r = test::run_command(BOTLAB_SIM_EXE, "--world '" + world + "' --start 0,0,0 --duration " +
                                                       std::to_string(duration_s) +
                                                       " --seed 2 --script square --out '" + log + "' " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return log;
}

// Counts of (channel, fingerprint) in a list of events.
std::map<std::pair<std::string, uint64_t>, int> census(const std::vector<LogEvent>& events) {
  std::map<std::pair<std::string, uint64_t>, int> n;
  for (const auto& e : events) ++n[{e.channel, read_fingerprint(e.data).value_or(0)}];
  return n;
}

// Checks a recording of a simulator run through mbot_compat --to both: each BotLab message has
// its current-MBot translation, the same number of each, with the right fields.
void expect_each_translated_once(const std::vector<LogEvent>& rec) {
  auto n = census(rec);
  const auto count = [&](const std::string& channel, int64_t hash) { return n[std::make_pair(channel, fp(hash))]; };
  const int odometry = count("ODOMETRY", lcmtypes::pose_xyt_t::getHash());
  EXPECT_GT(odometry, 100);
  EXPECT_EQ(count("MBOT_ODOMETRY", lcmtypes::pose_xyt_t::getHash()), odometry);
  const int imu = count("MBOT_IMU", lcmtypes::mbot_imu_t::getHash());
  EXPECT_GT(imu, 100);
  EXPECT_EQ(count("MBOT_IMU", mbot_lcm_msgs::mbot_imu_t::getHash()), imu);
  const int enc = count("MBOT_ENCODERS", lcmtypes::mbot_encoder_t::getHash());
  EXPECT_GT(enc, 100);
  EXPECT_EQ(count("MBOT_ENCODERS", mbot_lcm_msgs::mbot_encoders_t::getHash()), enc);
  // Field by field: the k-th translation of each is the k-th original translated.
  std::vector<lcmtypes::mbot_imu_t> botlab_imu;
  std::vector<mbot_lcm_msgs::mbot_imu_t> mbot_imu;
  std::vector<std::vector<uint8_t>> odo, mbot_odo;
  for (const auto& e : rec) {
    if (e.channel == "MBOT_IMU") {
      if (auto b = decode_message<lcmtypes::mbot_imu_t>(e.data)) botlab_imu.push_back(*b);
      if (auto m = decode_message<mbot_lcm_msgs::mbot_imu_t>(e.data)) mbot_imu.push_back(*m);
    }
    if (e.channel == "ODOMETRY") odo.push_back(e.data);
    if (e.channel == "MBOT_ODOMETRY") mbot_odo.push_back(e.data);
  }
  ASSERT_EQ(botlab_imu.size(), mbot_imu.size());
  for (std::size_t i = 0; i < botlab_imu.size(); ++i) {
    EXPECT_EQ(mbot_imu[i].utime, botlab_imu[i].utime);
    EXPECT_NEAR(mbot_imu[i].gyro[2], botlab_imu[i].gyro[2] / 57.29577951308232,
                1e-6 + 1e-6 * std::abs(mbot_imu[i].gyro[2]));
    EXPECT_EQ(mbot_imu[i].angles_rpy[2], botlab_imu[i].tb_angles[2]);
  }
  ASSERT_EQ(odo.size(), mbot_odo.size());
  for (std::size_t i = 0; i < odo.size(); ++i) EXPECT_EQ(odo[i], mbot_odo[i]);
}

struct Recorder {
  std::vector<LogEvent> events;
  static void on_message(const lcm_recv_buf_t* buf, const char* channel, void* self) {
    LogEvent e;
    e.timestamp_us = buf->recv_utime;
    e.channel = channel;
    const auto* bytes = static_cast<const uint8_t*>(buf->data);
    e.data.assign(bytes, bytes + buf->data_size);
    static_cast<Recorder*>(self)->events.push_back(std::move(e));
  }
};

TEST(MbotCompatLive, BothWaysOnOneMemqLcmTranslatesEachMessageOnce) {
  const fs::path dir = test::scratch_dir("mbot_compat_memq");
  const std::vector<LogEvent> sim = read_log_file(simulate(dir, 3.0));
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  MbotCompatNodeOptions options;
  options.to = CompatDirection::kBoth;
  MbotCompatNode node(options);
  LcmNodeAdapter adapter(lcm, node);
  Recorder recorder;
  lcm_subscription_t* all = lcm_subscribe(lcm.getUnderlyingLCM(), ".*", &Recorder::on_message, &recorder);
  ASSERT_NE(all, nullptr);
  for (const LogEvent& e : sim) {
    ASSERT_EQ(lcm.publish(e.channel, e.data.data(), static_cast<unsigned>(e.data.size())), 0);
    while (lcm.handleTimeout(0) > 0) {}
  }
  while (lcm.handleTimeout(10) > 0) {}
  lcm_unsubscribe(lcm.getUnderlyingLCM(), all);

  uint64_t translated = 0;
  for (const auto& s : node.routes()) translated += s.translated;
  EXPECT_EQ(recorder.events.size(), sim.size() + translated) << "something was published more than once";
  EXPECT_EQ(node.counters().echoes_dropped, translated);
  EXPECT_GT(translated, 500u);
  expect_each_translated_once(recorder.events);
  fs::remove_all(dir);
}

// The number in the last "in N" status line of mbot_compat.
long last_received(const std::string& output) {
  static const std::regex in_count(R"(\| in (\d+) \|)");
  long n = -1;
  for (auto it = std::sregex_iterator(output.begin(), output.end(), in_count); it != std::sregex_iterator(); ++it)
    n = std::stol((*it)[1]);
  return n;
}

TEST(MbotCompatLive, SimulatorRunRecordedThroughMbotCompatOverTcpqAsSeparatePrograms) {
  const fs::path hub_script = test::source_dir() / "tests/pil/harness/twin/hub.mjs";
  if (test::run_command("node", "--version").exit_code != 0 || !fs::exists(hub_script))
    GTEST_SKIP() << "node (for the tcpq hub on 127.0.0.1, " << hub_script << ") is not available";
  if (test::run_command("sh", "-c 'command -v lcm-logger'").exit_code != 0)
    GTEST_SKIP() << "lcm-logger is not installed";
  const fs::path dir = test::scratch_dir("mbot_compat_tcpq");
  test::Child hub({"node", hub_script.string()}, dir / "hub.out", true);
  ASSERT_TRUE(hub.started());
  const auto url = hub.wait_for(std::regex(R"(lcm (tcpq://127\.0\.0\.1:\d+))"), 20.0);
  ASSERT_TRUE(url) << hub.output();
  const fs::path recording = dir / "recording.log";
  test::Child logger({"lcm-logger", "--lcm-url=" + *url, "-f", recording.string()}, dir / "logger.out");
  test::Child compat({BOTLAB_COMPAT_EXE, "--lcm-url", *url, "--to", "both", "--status-period", "0.2"},
                     dir / "compat.out");
  ASSERT_TRUE(compat.wait_for(std::regex("listening on"), 20.0)) << compat.output();
  ASSERT_TRUE(compat.wait_for(std::regex(R"(\| in 0 \|)"), 20.0)) << compat.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the logger's subscription
  const std::string world = (test::source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string();
  const auto sim = test::run_command(
      BOTLAB_SIM_EXE,
      "--world '" + world + "' --start 0,0,0 --duration 3 --seed 2 --script square --lcm-url '" + *url + "'");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // Until mbot_compat has heard everything (its count stops changing for a second).
  long heard = -2;
  for (int quiet = 0, i = 0; quiet < 5 && i < 300; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const long now = last_received(compat.output());
    quiet = (now == heard) ? quiet + 1 : 0;
    heard = now;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the logger's flush interval
  EXPECT_TRUE(WIFEXITED(compat.stop(SIGINT))) << compat.output();
  logger.stop(SIGINT);
  hub.stop(SIGTERM);
  const std::vector<LogEvent> rec = read_log_file(recording.string());
  std::printf("recorded %zu events; mbot_compat heard %ld\n", rec.size(), heard);
  expect_each_translated_once(rec);
  EXPECT_NE(compat.output().find("own echoes dropped"), std::string::npos) << compat.output();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace botlab
