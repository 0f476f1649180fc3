// lcmtypes/mbot_lcm_msgs must be the current MBot's message set exactly: the fingerprints and
// encodings of our generated C++ types are checked against Python bindings that LCM's own
// generator (lcm-gen, the one the build uses) makes at test time from the unchanged definitions
// in ../shared/data/mbot_lcm_msgs (skipped with a message when that folder is absent).
// Also pinned: which mbot_lcm_msgs types share a fingerprint with a BotLab type (the channels
// mbot_compat leaves alone) and which do not (the ones it translates).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/message_received_t.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "lcmtypes/timestamp_t.hpp"
#include "mbot_lcm_msgs/exploration_status_t.hpp"
#include "mbot_lcm_msgs/joy_t.hpp"
#include "mbot_lcm_msgs/lidar_t.hpp"
#include "mbot_lcm_msgs/mbot_analog_t.hpp"
#include "mbot_lcm_msgs/mbot_apriltag_array_t.hpp"
#include "mbot_lcm_msgs/mbot_cone_array_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"
#include "mbot_lcm_msgs/mbot_message_received_t.hpp"
#include "mbot_lcm_msgs/mbot_motor_pwm_t.hpp"
#include "mbot_lcm_msgs/mbot_motor_vel_t.hpp"
#include "mbot_lcm_msgs/mbot_slam_reset_t.hpp"
#include "mbot_lcm_msgs/occupancy_grid_t.hpp"
#include "mbot_lcm_msgs/particles_t.hpp"
#include "mbot_lcm_msgs/path2D_t.hpp"
#include "mbot_lcm_msgs/planner_request_t.hpp"
#include "mbot_lcm_msgs/point3D_t.hpp"
#include "mbot_lcm_msgs/pose2D_t.hpp"
#include "mbot_lcm_msgs/pose3D_t.hpp"
#include "mbot_lcm_msgs/slam_status_t.hpp"
#include "mbot_lcm_msgs/timestamp_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"
#include "mbot_lcm_msgs/twist3D_t.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string hex_of(int64_t hash) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(static_cast<uint64_t>(hash)));
  return text;
}

template <class Message>
std::string encoded_hex(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  std::string text;
  char pair[3];
  for (uint8_t b : bytes) {
    std::snprintf(pair, sizeof(pair), "%02x", b);
    text += pair;
  }
  return text;
}

// Generates the reference bindings once per test program into a scratch folder.
class MbotLcmMsgsReference : public ::testing::Test {
 protected:
  void SetUp() override {
    definitions_ = botlab::test::shared_data_dir() / "mbot_lcm_msgs";
    if (!fs::exists(definitions_ / "pose2D_t.lcm")) {
      GTEST_SKIP() << "the unchanged mbot_lcm_msgs definitions were not found at " << definitions_
                   << " (set BOTLAB_SHARED_DATA to the folder holding mbot_lcm_msgs/)";
    }
    out_ = botlab::test::scratch_dir("mbot_lcm_msgs_reference");
    std::string files;
    for (const auto& entry : fs::directory_iterator(definitions_)) {
      if (entry.path().extension() == ".lcm") files += " '" + entry.path().string() + "'";
    }
    const auto gen = botlab::test::run_command(BOTLAB_LCM_GEN, "--python --ppath '" + out_.string() + "'" + files);
    ASSERT_EQ(gen.exit_code, 0) << gen.output;
    script_ = botlab::test::source_dir() / "tests/unit/messages/mbot_lcm_reference.py";
  }
  void TearDown() override {
    if (!out_.empty()) fs::remove_all(out_);
  }

  std::string reference(const std::string& args) {
    const auto r =
        botlab::test::run_command(BOTLAB_PYTHON3, "'" + script_.string() + "' '" + out_.string() + "' " + args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
  }

  fs::path definitions_, out_, script_;
};

TEST_F(MbotLcmMsgsReference, EveryFingerprintMatchesTheGeneratorsOnTheUnchangedDefinitions) {
  const std::map<std::string, int64_t> ours = {
      {"exploration_status_t", mbot_lcm_msgs::exploration_status_t::getHash()},
      {"joy_t", mbot_lcm_msgs::joy_t::getHash()},
      {"lidar_t", mbot_lcm_msgs::lidar_t::getHash()},
      {"mbot_analog_t", mbot_lcm_msgs::mbot_analog_t::getHash()},
      {"mbot_apriltag_array_t", mbot_lcm_msgs::mbot_apriltag_array_t::getHash()},
      {"mbot_apriltag_t", mbot_lcm_msgs::mbot_apriltag_t::getHash()},
      {"mbot_cone_array_t", mbot_lcm_msgs::mbot_cone_array_t::getHash()},
      {"mbot_cone_t", mbot_lcm_msgs::mbot_cone_t::getHash()},
      {"mbot_encoders_t", mbot_lcm_msgs::mbot_encoders_t::getHash()},
      {"mbot_imu_t", mbot_lcm_msgs::mbot_imu_t::getHash()},
      {"mbot_message_received_t", mbot_lcm_msgs::mbot_message_received_t::getHash()},
      {"mbot_motor_pwm_t", mbot_lcm_msgs::mbot_motor_pwm_t::getHash()},
      {"mbot_motor_vel_t", mbot_lcm_msgs::mbot_motor_vel_t::getHash()},
      {"mbot_slam_reset_t", mbot_lcm_msgs::mbot_slam_reset_t::getHash()},
      {"occupancy_grid_t", mbot_lcm_msgs::occupancy_grid_t::getHash()},
      {"particle_t", mbot_lcm_msgs::particle_t::getHash()},
      {"particles_t", mbot_lcm_msgs::particles_t::getHash()},
      {"path2D_t", mbot_lcm_msgs::path2D_t::getHash()},
      {"planner_request_t", mbot_lcm_msgs::planner_request_t::getHash()},
      {"point3D_t", mbot_lcm_msgs::point3D_t::getHash()},
      {"pose2D_t", mbot_lcm_msgs::pose2D_t::getHash()},
      {"pose3D_t", mbot_lcm_msgs::pose3D_t::getHash()},
      {"slam_status_t", mbot_lcm_msgs::slam_status_t::getHash()},
      {"timestamp_t", mbot_lcm_msgs::timestamp_t::getHash()},
      {"twist2D_t", mbot_lcm_msgs::twist2D_t::getHash()},
      {"twist3D_t", mbot_lcm_msgs::twist3D_t::getHash()},
  };
  std::istringstream lines(reference("fingerprints"));
  std::map<std::string, std::string> theirs;
  std::string name, fingerprint;
  while (lines >> name >> fingerprint) theirs[name] = fingerprint;
  ASSERT_EQ(theirs.size(), ours.size()) << "the reference set and lcmtypes/mbot_lcm_msgs differ in types";
  for (const auto& [type, hash] : ours) {
    ASSERT_TRUE(theirs.count(type)) << type << " is not in the reference set";
    EXPECT_EQ(hex_of(hash), theirs[type]) << type;
  }
}

// Messages filled with distinct values (floats exact in binary, so the comparison is exact),
// encoded by our C++ types, decoded by the reference bindings: every field must come back.
TEST_F(MbotLcmMsgsReference, OurEncodingsDecodeFieldForFieldWithTheReference) {
  std::vector<std::pair<std::string, std::string>> messages;  // type, hex
  std::vector<json> expected;

  mbot_lcm_msgs::pose2D_t pose;
  pose.utime = 1234567890123;
  pose.x = 1.5f;
  pose.y = -2.25f;
  pose.theta = 0.75f;
  messages.emplace_back("pose2D_t", encoded_hex(pose));
  expected.push_back({{"utime", 1234567890123LL}, {"x", 1.5}, {"y", -2.25}, {"theta", 0.75}});

  mbot_lcm_msgs::twist2D_t twist;
  twist.utime = 42;
  twist.vx = 0.25f;
  twist.vy = -0.125f;
  twist.wz = 1.5f;
  messages.emplace_back("twist2D_t", encoded_hex(twist));
  expected.push_back({{"utime", 42}, {"vx", 0.25}, {"vy", -0.125}, {"wz", 1.5}});

  mbot_lcm_msgs::mbot_encoders_t enc;
  enc.utime = 7;
  enc.ticks[0] = int64_t{1} << 40;
  enc.ticks[1] = -5;
  enc.ticks[2] = 3;
  enc.delta_ticks[0] = 100000;
  enc.delta_ticks[1] = -4;
  enc.delta_ticks[2] = 0;
  enc.delta_time = 10000;
  messages.emplace_back("mbot_encoders_t", encoded_hex(enc));
  expected.push_back(
      {{"utime", 7}, {"ticks", {int64_t{1} << 40, -5, 3}}, {"delta_ticks", {100000, -4, 0}}, {"delta_time", 10000}});

  mbot_lcm_msgs::mbot_imu_t imu;
  imu.utime = 8;
  for (int i = 0; i < 3; ++i) {
    imu.gyro[i] = 0.5f * static_cast<float>(i + 1);
    imu.accel[i] = -1.0f - static_cast<float>(i);
    imu.mag[i] = 16.0f + static_cast<float>(i);
    imu.angles_rpy[i] = 0.125f * static_cast<float>(i);
  }
  imu.angles_quat[0] = 0.5f;
  imu.angles_quat[1] = -0.5f;
  imu.angles_quat[2] = 0.5f;
  imu.angles_quat[3] = -0.5f;
  imu.temp = 25.5f;
  messages.emplace_back("mbot_imu_t", encoded_hex(imu));
  expected.push_back({{"utime", 8},
                      {"gyro", {0.5, 1.0, 1.5}},
                      {"accel", {-1.0, -2.0, -3.0}},
                      {"mag", {16.0, 17.0, 18.0}},
                      {"angles_rpy", {0.0, 0.125, 0.25}},
                      {"angles_quat", {0.5, -0.5, 0.5, -0.5}},
                      {"temp", 25.5}});

  mbot_lcm_msgs::exploration_status_t status;
  status.utime = 9;
  status.state = mbot_lcm_msgs::exploration_status_t::STATE_RETURNING_HOME;
  status.status = mbot_lcm_msgs::exploration_status_t::STATUS_COMPLETE;
  messages.emplace_back("exploration_status_t", encoded_hex(status));
  expected.push_back({{"utime", 9}, {"state", 2}, {"status", 1}});

  mbot_lcm_msgs::path2D_t path;
  path.utime = 10;
  path.path_length = 2;
  path.path.resize(2);
  path.path[0].utime = 11;
  path.path[0].x = 0.5f;
  path.path[1].utime = 12;
  path.path[1].y = -0.5f;
  path.path[1].theta = 3.0f;
  messages.emplace_back("path2D_t", encoded_hex(path));
  expected.push_back({{"utime", 10},
                      {"path_length", 2},
                      {"path",
                       {{{"utime", 11}, {"x", 0.5}, {"y", 0.0}, {"theta", 0.0}},
                        {{"utime", 12}, {"x", 0.0}, {"y", -0.5}, {"theta", 3.0}}}}});

  mbot_lcm_msgs::particles_t particles;
  particles.utime = 13;
  particles.num_particles = 1;
  particles.particles.resize(1);
  particles.particles[0].pose.x = 2.0f;
  particles.particles[0].parent_pose.y = 1.0f;
  particles.particles[0].weight = 0.1;
  messages.emplace_back("particles_t", encoded_hex(particles));
  expected.push_back({{"utime", 13},
                      {"num_particles", 1},
                      {"particles",
                       {{{"pose", {{"utime", 0}, {"x", 2.0}, {"y", 0.0}, {"theta", 0.0}}},
                         {"parent_pose", {{"utime", 0}, {"x", 0.0}, {"y", 1.0}, {"theta", 0.0}}},
                         {"weight", 0.1}}}}});

  mbot_lcm_msgs::occupancy_grid_t grid;
  grid.utime = 14;
  grid.origin_x = -5.0f;
  grid.origin_y = -2.5f;
  grid.meters_per_cell = 0.05f;
  grid.width = 3;
  grid.height = 2;
  grid.num_cells = 6;
  grid.cells = {-127, -1, 0, 1, 100, 127};
  messages.emplace_back("occupancy_grid_t", encoded_hex(grid));
  expected.push_back({{"utime", 14},
                      {"origin_x", -5.0},
                      {"origin_y", -2.5},
                      {"meters_per_cell", static_cast<double>(0.05f)},
                      {"width", 3},
                      {"height", 2},
                      {"num_cells", 6},
                      {"cells", {-127, -1, 0, 1, 100, 127}}});

  mbot_lcm_msgs::mbot_message_received_t confirm;
  confirm.utime = 15;
  confirm.creation_time = 10;
  confirm.channel = "CONTROLLER_PATH";
  messages.emplace_back("mbot_message_received_t", encoded_hex(confirm));
  expected.push_back({{"utime", 15}, {"creation_time", 10}, {"channel", "CONTROLLER_PATH"}});

  mbot_lcm_msgs::mbot_slam_reset_t reset;
  reset.utime = 16;
  reset.slam_mode = 2;
  reset.slam_map_location = "maps/current.map";
  reset.retain_pose = 1;
  messages.emplace_back("mbot_slam_reset_t", encoded_hex(reset));
  expected.push_back(
      {{"utime", 16}, {"slam_mode", 2}, {"slam_map_location", "maps/current.map"}, {"retain_pose", true}});

  mbot_lcm_msgs::mbot_apriltag_array_t tags;
  tags.utime = 17;
  tags.array_size = 1;
  tags.detections.resize(1);
  tags.detections[0].tag_id = 23;
  tags.detections[0].pose.z = 0.75f;
  tags.detections[0].pose.angles_quat[0] = 1.0f;
  messages.emplace_back("mbot_apriltag_array_t", encoded_hex(tags));
  expected.push_back({{"utime", 17},
                      {"array_size", 1},
                      {"detections",
                       {{{"tag_id", 23},
                         {"pose",
                          {{"utime", 0},
                           {"x", 0.0},
                           {"y", 0.0},
                           {"z", 0.75},
                           {"angles_rpy", {0.0, 0.0, 0.0}},
                           {"angles_quat", {1.0, 0.0, 0.0, 0.0}}}}}}}});

  std::string input;
  for (const auto& [type, hex] : messages) input += type + " " + hex + "\n";
  const fs::path input_file = out_ / "messages.txt";
  std::ofstream(input_file) << input;
  std::istringstream lines(reference("decode < '" + input_file.string() + "'"));
  std::string line;
  std::size_t i = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, messages.size()) << "more answers than messages: " << line;
    const json answer = json::parse(line);
    EXPECT_EQ(answer["type"], messages[i].first);
    ASSERT_TRUE(answer["decoded"].get<bool>()) << messages[i].first << ": " << answer.dump();
    EXPECT_TRUE(answer["roundtrip"].get<bool>()) << messages[i].first << " re-encodes differently";
    EXPECT_EQ(answer["value"], expected[i])
        << messages[i].first << "\n theirs: " << answer["value"].dump() << "\n ours:   " << expected[i].dump();
    ++i;
  }
  EXPECT_EQ(i, messages.size());
}

// No shared data needed: which types of the two sets are the same bytes on the wire.
TEST(MbotLcmMsgsAgainstBotlab, TypesWithTheSameFieldsShareTheFingerprint) {
  EXPECT_EQ(mbot_lcm_msgs::pose2D_t::getHash(), lcmtypes::pose_xyt_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::lidar_t::getHash(), lcmtypes::lidar_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::occupancy_grid_t::getHash(), lcmtypes::occupancy_grid_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::particles_t::getHash(), lcmtypes::particles_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::path2D_t::getHash(), lcmtypes::robot_path_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::mbot_message_received_t::getHash(), lcmtypes::message_received_t::getHash());
  EXPECT_EQ(mbot_lcm_msgs::timestamp_t::getHash(), lcmtypes::timestamp_t::getHash());
}

TEST(MbotLcmMsgsAgainstBotlab, TheTranslatedTypesDiffer) {
  EXPECT_NE(mbot_lcm_msgs::mbot_imu_t::getHash(), lcmtypes::mbot_imu_t::getHash());
  EXPECT_NE(mbot_lcm_msgs::mbot_encoders_t::getHash(), lcmtypes::mbot_encoder_t::getHash());
  EXPECT_NE(mbot_lcm_msgs::exploration_status_t::getHash(), lcmtypes::exploration_status_t::getHash());
  EXPECT_NE(mbot_lcm_msgs::twist2D_t::getHash(), lcmtypes::mbot_motor_command_t::getHash());
}

}  // namespace
