// The slam program's contract: deterministic output logs, readable with known types, clear
// errors for bad input that continue where they can, its command line and config file, and the
// live mode on an in-process LCM (memq://; never multicast in tests).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "botlab/apps/slam_node/slam_live.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/lidar_conversion.hpp"
#include "lcmtypes/occupancy_grid_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

constexpr char kSquare[] = "sweep_drive_square_10mx10m_5cm";

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// A copy of a log with its events passed through `edit` (return false to drop an event).
template <class Edit>
std::string edited_copy(const std::string& in, const std::string& out, Edit edit) {
  LogWriter writer(out);
  for (LogEvent e : read_log_file(in)) {
    if (edit(e)) writer.write(e);
  }
  writer.flush();
  return out;
}

TEST(SlamProgram, SameSeedSameOutputBytesOtherSeedOtherBytes) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_determinism");
  auto run = [&](const std::string& name, const std::string& seed) {
    const std::string out = (dir / name).string();
    run_slam({"--log", real_log(kSquare), "--out", out, "--seed", seed, "--num-particles", "200"});
    return bytes_of(out);
  };
  const std::string a = run("a.log", "7"), b = run("b.log", "7"), c = run("c.log", "8");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(SlamProgram, OutputLogIsInTimeOrderWithEveryAddedChannelDecoding) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string out = (scratch_dir("slam_output") / "out.log").string();
  run_slam({"--log", real_log(kSquare), "--out", out});
  std::set<std::string> unknown_in_input;
  std::map<std::string, int> input_counts;
  for (const LogEvent& e : read_log_file(real_log(kSquare))) {
    ++input_counts[e.channel];
    if (!identify_type(read_fingerprint(e.data).value_or(0), e.channel)) unknown_in_input.insert(e.channel);
  }
  std::vector<LogProblem> problems;
  const std::vector<LogEvent> events = read_log_file(out, &problems);
  EXPECT_TRUE(problems.empty());
  std::map<std::string, int> counts;
  TimestampUs last = 0;
  for (const LogEvent& e : events) {
    ++counts[e.channel];
    EXPECT_GE(e.timestamp_us, last);
    last = e.timestamp_us;
    const MessageType* type = identify_type(read_fingerprint(e.data).value_or(0), e.channel);
    if (!type) {
      EXPECT_TRUE(unknown_in_input.count(e.channel)) << e.channel;
      continue;
    }
    EXPECT_TRUE(type->decodes(e.data)) << e.channel;
  }
  EXPECT_GT(counts["SLAM_POSE"], 100);
  EXPECT_EQ(counts["SLAM_PARTICLES"], counts["SLAM_POSE"]);
  EXPECT_GE(counts["SLAM_MAP"], 20);
  // The staff's outputs are kept under new names; everything else is copied.
  EXPECT_EQ(counts["SLAM_POSE_INPUT"], input_counts["SLAM_POSE"]);
  EXPECT_EQ(counts["SLAM_MAP_INPUT"], input_counts["SLAM_MAP"]);
  EXPECT_EQ(counts["LIDAR"], input_counts["LIDAR"]);
  EXPECT_EQ(counts["TRUE_POSE"], input_counts["TRUE_POSE"]);
}

TEST(SlamProgram, MissingChannelIsNamedWithWhatTheModeNeeds) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string log = edited_copy(real_log(kSquare), (scratch_dir("slam_missing") / "no_odo.log").string(),
                                      [](const LogEvent& e) { return e.channel != "ODOMETRY"; });
  try {
    run_slam({"--log", log});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("'ODOMETRY'"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("full-slam needs odometry"), std::string::npos) << e.what();
  }
  // Mapping only from a channel that is absent.
  EXPECT_THROW(run_slam({"--log", log, "--mapping-only", "--pose-channel", "NO_SUCH_POSES"}), InputError);
}

TEST(SlamProgram, DamagedLogsAreReportedAndProcessingContinues) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_damage");
  std::string bytes = bytes_of(real_log(kSquare));
  const std::string truncated = (dir / "truncated.log").string(), corrupt = (dir / "corrupt.log").string();
  write_bytes(truncated, bytes.substr(0, bytes.size() - 777));
  // Garbage over an event header in the middle of the file (sync word 0xEDA1DA01 onwards).
  const std::size_t header = bytes.find(std::string("\xED\xA1\xDA\x01", 4), bytes.size() / 2);
  ASSERT_NE(header, std::string::npos);
  for (std::size_t i = header; i < header + 40; ++i) bytes[i] = static_cast<char>(0x5a);
  write_bytes(corrupt, bytes);
  for (const std::string& log : {truncated, corrupt}) {
    const nlohmann::json r = run_slam({"--log", log, "--num-particles", "100"});
    EXPECT_FALSE(r["log_problems"].empty()) << log;
    EXPECT_GT(r["scans"]["processed"].get<int>(), 110) << log;
  }
}

TEST(SlamProgram, UndecodableScansAndOdometryJumpsAreCountedAndSurvived) {
  BOTLAB_REQUIRE_SHARED_DATA();
  int lidar_seen = 0, odometry_seen = 0;
  const std::string log =
      edited_copy(real_log(kSquare), (scratch_dir("slam_bad_messages") / "bad.log").string(), [&](LogEvent& e) {
        if (e.channel == "LIDAR" && ++lidar_seen % 10 == 0) {
          e.data[8 + 8 + 3] ^= 0x40;  // num_ranges no longer matches the arrays: does not decode
        }
        if (e.channel == "ODOMETRY" && (++odometry_seen == 699 || odometry_seen == 700)) {  // one message, sent twice
          auto msg = decode_message<lcmtypes::odometry_t>(e.data);
          msg->x += 3.0f;  // a glitch of 3 m for one message
          e.data = encode_message(*msg);
        }
        return true;
      });
  const nlohmann::json r = run_slam({"--log", log, "--num-particles", "100"});
  EXPECT_EQ(r["scans"]["undecodable"].get<int>(), 12);
  EXPECT_EQ(r["odometry"]["jumps"].get<int>(), 2);  // the glitch and the return from it
  EXPECT_GT(r["scans"]["processed"].get<int>(), 100);
  EXPECT_LT(final_error(r, "log-time", "slam"), 0.1);
}

// botlab-log rms evaluates any pose channel exactly as the slam report does, on every clock.
TEST(SlamProgram, RmsCommandMatchesTheReportOnEveryClock) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto dir = scratch_dir("slam_rms");
  const nlohmann::json report = run_slam({"--log", real_log(kSquare), "--num-particles", "100"});
  for (const char* clock : {"log-time", "lidar-offset", "lag-corrected", "retimed"}) {
    RmsCommand c;
    c.log_path = real_log(kSquare);
    c.channel = "SLAM_POSE";
    c.clock = clock;
    c.truth_point = "auto";
    c.json = true;
    c.errors_csv = (dir / (std::string(clock) + ".csv")).string();
    std::ostringstream out, err;
    run_rms_command(c, out, err);
    const nlohmann::json j = nlohmann::json::parse(out.str());
    const nlohmann::json& want = report.at(kCentre).at(clock).at("SLAM_POSE_INPUT");
    EXPECT_DOUBLE_EQ(j.at(clock).at("rms_distance_m").get<double>(), want.at("rms_distance_m").get<double>()) << clock;
    EXPECT_EQ(j.at(clock).at("compared"), want.at("compared")) << clock;
    std::ifstream csv(c.errors_csv);
    std::size_t lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, want.at("compared").get<std::size_t>() + 1) << clock;  // and the header
    // RPE (d = 1, 20) and ATE, the same in both; RPE ignores the alignment, and ATE is the best
    // fit's RMS.
    EXPECT_EQ(j.at(clock).at("relative_pose_error"), want.at("relative_pose_error")) << clock;
    EXPECT_EQ(j.at(clock).at("absolute_trajectory_error_best_fit"), want.at("absolute_trajectory_error_best_fit"))
        << clock;
    const nlohmann::json& best_fit = report.at(kCentreBestFit).at(clock).at("SLAM_POSE_INPUT");
    const nlohmann::json& rpe = want.at("relative_pose_error");
    ASSERT_EQ(rpe.size(), 2u) << clock;
    for (std::size_t k = 0; k < rpe.size(); ++k) {
      EXPECT_EQ(rpe[k].at("d"), k == 0 ? 1 : 20);
      EXPECT_GT(rpe[k].at("pairs").get<int>(), 50) << clock;
      for (const char* part : {"translation_m", "rotation_rad"}) {
        EXPECT_NEAR(rpe[k].at(part).at("rms").get<double>(),
                    best_fit.at("relative_pose_error")[k].at(part).at("rms").get<double>(), 1e-9)
            << clock << " " << part;
      }
    }
    EXPECT_NEAR(want.at("absolute_trajectory_error_best_fit").at("position_m").at("rms").get<double>(),
                best_fit.at("rms_distance_m").get<double>(), 1e-9)
        << clock;
  }
  // A strict gap limit skips estimates in the truth's dropouts on the arrival clock.
  RmsCommand strict;
  strict.log_path = real_log(kSquare);
  strict.clock = "log-time";
  strict.max_truth_gap_s = 0.15;
  strict.json = true;
  std::ostringstream out, err;
  run_rms_command(strict, out, err);
  EXPECT_GT(nlohmann::json::parse(out.str()).at("log-time").at("skipped").get<int>(), 10);
  strict.clock = "all";
  strict.errors_csv = (dir / "all.csv").string();
  EXPECT_THROW(run_rms_command(strict, out, err), InputError);
}

TEST(SlamProgram, InconsistentLidarMessageIsRejected) {
  lcmtypes::lidar_t msg;
  msg.num_ranges = 3;
  msg.ranges = {1, 2, 3};
  msg.thetas = {0, 1};
  msg.times = {0, 0, 0};
  std::string why;
  EXPECT_FALSE(scan_from_message(msg, slam::AngleConvention::kClockwise, &why));
  EXPECT_NE(why.find("num_ranges 3"), std::string::npos);
  msg.thetas.push_back(2);
  EXPECT_TRUE(scan_from_message(msg, slam::AngleConvention::kClockwise));
}

TEST(SlamProgram, CommandLineRefusesAbsurdParticleCountsAndUnknownConfigKeys) {
  EXPECT_THROW(parse_slam_args({"--lcm-url", "memq://", "--num-particles", "0"}), CLI::ValidationError);
  EXPECT_THROW(parse_slam_args({"--lcm-url", "memq://", "--num-particles", "100000000"}), CLI::ValidationError);
  const auto dir = scratch_dir("slam_config");
  const std::string good = (dir / "good.ini").string(), bad = (dir / "bad.ini").string();
  write_bytes(good, "num-particles = 321\nhit-odds = 4\nk1 = 0.02\n");
  write_bytes(bad, "num-particles = 321\nnum-particle = 5\n");
  const SlamProgramOptions o = parse_slam_args({"--lcm-url", "memq://", "--config", good});
  EXPECT_EQ(o.slam.filter.num_particles, 321);
  EXPECT_EQ(o.slam.mapper.hit_odds, 4);
  EXPECT_DOUBLE_EQ(o.slam.action.rot_var_per_rot2, 0.02);
  EXPECT_THROW(parse_slam_args({"--lcm-url", "memq://", "--config", bad}), CLI::ConfigError);
  EXPECT_THROW(parse_slam_args({"--mapping-only", "--action-only", "--lcm-url", "memq://"}), CLI::ExcludesError);
}

TEST(SlamProgram, GridWorldPresetSetsItsThreeOptionsAndExplicitOnesWin) {
  const SlamProgramOptions plain = parse_slam_args({"--lcm-url", "memq://"});
  EXPECT_FALSE(plain.slam.mapper.auto_boundary_margin);
  EXPECT_EQ(plain.slam.sensor.field, slam::LikelihoodFieldKind::kCellCentres);
  EXPECT_EQ(plain.slam.action.rot_var_per_trans2, 0.0);
  const SlamProgramOptions grid = parse_slam_args({"--lcm-url", "memq://", "--grid-world"});
  EXPECT_TRUE(grid.slam.mapper.auto_boundary_margin);
  EXPECT_EQ(grid.slam.sensor.field, slam::LikelihoodFieldKind::kObservedFaces);
  EXPECT_DOUBLE_EQ(grid.slam.action.rot_var_per_trans2, 0.01);
  // Given before or after the preset, an explicit option overrides it.
  for (const auto& args : {std::vector<std::string>{"--lcm-url", "memq://", "--grid-world", "--likelihood-field",
                                                    "centres", "--rot-var-per-trans2", "0.002"},
                           std::vector<std::string>{"--lcm-url", "memq://", "--likelihood-field", "centres",
                                                    "--rot-var-per-trans2", "0.002", "--grid-world"}}) {
    const SlamProgramOptions o = parse_slam_args(args);
    EXPECT_TRUE(o.slam.mapper.auto_boundary_margin);
    EXPECT_EQ(o.slam.sensor.field, slam::LikelihoodFieldKind::kCellCentres);
    EXPECT_DOUBLE_EQ(o.slam.action.rot_var_per_trans2, 0.002);
  }
}

TEST(SlamProgram, LiveModeOnMemqPublishesPosesMapsAndParticles) {
  BOTLAB_REQUIRE_SHARED_DATA();
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  SlamProgramOptions o = parse_slam_args({"--lcm-url", "memq://", "--num-particles", "100"});
  LiveSlam live(lcm, o.node, o.slam, std::nullopt);
  std::map<std::string, int> received;
  struct Counter {
    std::map<std::string, int>* counts;
    void on(const lcm::ReceiveBuffer*, const std::string& channel) { ++(*counts)[channel]; }
  } counter{&received};
  for (const char* channel : {"SLAM_POSE", "SLAM_MAP", "SLAM_PARTICLES"})
    lcm.subscribe(channel, &Counter::on, &counter);
  for (const LogEvent& e : read_log_file(real_log(kSquare))) {
    if (e.channel != "LIDAR" && e.channel != "ODOMETRY") continue;
    lcm.publish(e.channel, e.data.data(), static_cast<unsigned int>(e.data.size()));
    while (lcm.handleTimeout(0) > 0) {}
  }
  EXPECT_GT(received["SLAM_POSE"], 100);
  EXPECT_EQ(received["SLAM_PARTICLES"], received["SLAM_POSE"]);
  EXPECT_GE(received["SLAM_MAP"], 20);
  EXPECT_EQ(live.node().core().counters().scans_processed, static_cast<uint64_t>(received["SLAM_POSE"]));
}

}  // namespace
}  // namespace botlab::test
