// `botlab-log import-carmen` as a user runs it: the three Radish logs of ../shared/data/radish
// converted and read back (scan and beam counts, TRUE_POSE = the input's poses, odometry at
// every scan, one strictly increasing clock, `botlab-log info` on the output), and what a user
// sees for a damaged CARMEN file (no data needed).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "botlab/logtools/carmen/carmen_log.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

test::CommandResult run(const std::string& args) { return test::run_command(BOTLAB_LOG_EXE, args); }

std::filesystem::path radish(const std::string& name) { return test::shared_data_dir() / "radish" / name; }

#define REQUIRE_RADISH()                                                         \
  do {                                                                           \
    if (!std::filesystem::exists(radish(""))) {                                  \
      GTEST_SKIP() << "Radish data not found at " << radish("")                  \
                   << " (set BOTLAB_SHARED_DATA to the folder holding radish/)"; \
    }                                                                            \
  } while (0)

struct Dataset {
  const char* name;
  std::size_t scans;
  int beams;
  uint64_t repaired;  // timestamps that repeat (csail's six significant digits)
};

void PrintTo(const Dataset& d, std::ostream* os) { *os << d.name; }

class RadishImport : public ::testing::TestWithParam<Dataset> {};

template <class Message>
Message decode(const LogEvent& e) {
  Message m;
  EXPECT_GT(m.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0) << e.channel;
  return m;
}

TEST_P(RadishImport, ConvertsEveryScanWithItsPoseOnOneClock) {
  REQUIRE_RADISH();
  const Dataset& d = GetParam();
  const auto in = radish(std::string(d.name) + "-corrected.log.gz");
  const auto dir = test::scratch_dir(std::string("radish_") + d.name);
  const auto out = dir / "out.log";
  const auto r = run("import-carmen " + in.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(json["scans"], d.scans);
  EXPECT_EQ(json["skipped_lines_by_reason"].size(), 0u);
  EXPECT_EQ(json["odometry_source"], "synthesized");
  EXPECT_EQ(json["timestamps"][0]["repaired"], d.repaired);
  EXPECT_EQ(json["beams_per_scan"][std::to_string(d.beams)], d.scans);

  // The input's own scans, read by the library, to compare poses with.
  const carmen::CarmenLog input = carmen::read_carmen_log(in.string());
  ASSERT_EQ(input.lasers.size(), d.scans);
  std::vector<LogProblem> problems;
  const auto events = read_log_file(out.string(), &problems);
  EXPECT_TRUE(problems.empty());
  std::vector<lcmtypes::lidar_t> scans;
  std::vector<lcmtypes::pose_xyt_t> truth;
  std::set<int64_t> odometry_times;
  TimestampUs previous_event = 0;
  for (const LogEvent& e : events) {
    EXPECT_GE(e.timestamp_us, previous_event);
    previous_event = e.timestamp_us;
    if (e.channel == channels::kLidar) {
      scans.push_back(decode<lcmtypes::lidar_t>(e));
      EXPECT_EQ(scans.back().utime, e.timestamp_us);
    } else if (e.channel == channels::kTruePose) {
      truth.push_back(decode<lcmtypes::pose_xyt_t>(e));
      EXPECT_EQ(truth.back().utime, e.timestamp_us);
    } else if (e.channel == channels::kOdometry) {
      const auto odom = decode<lcmtypes::odometry_t>(e);
      EXPECT_EQ(odom.utime, e.timestamp_us);
      odometry_times.insert(odom.utime);
    } else {
      ADD_FAILURE() << "unexpected channel " << e.channel;
    }
  }
  ASSERT_EQ(scans.size(), d.scans);
  ASSERT_EQ(truth.size(), d.scans);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const lcmtypes::lidar_t& s = scans[i];
    if (i > 0) {
      ASSERT_LT(scans[i - 1].utime, s.utime) << "scan " << i;  // repaired times increase
    }
    ASSERT_EQ(s.num_ranges, d.beams);
    EXPECT_NEAR(s.thetas[0], kPi / 2, 1e-5);  // the robot's right, clockwise
    for (int k = 0; k < s.num_ranges; ++k) {
      const auto b = static_cast<std::size_t>(k);
      ASSERT_EQ(s.times[b], s.utime);
      ASSERT_GE(s.thetas[b], 0.0f);
      ASSERT_LT(s.thetas[b], static_cast<float>(2 * kPi));
      ASSERT_GE(s.ranges[b], 0.0f);
      ASSERT_LT(s.ranges[b], 50.0f);  // no-return readings (50 m in aces, 81.91 m) are 0
    }
    EXPECT_TRUE(odometry_times.count(s.utime)) << "no odometry at scan " << i;
    EXPECT_EQ(truth[i].utime, s.utime);
    const Pose2& p = input.lasers[i].laser_pose;
    ASSERT_NEAR(truth[i].x, p.x, 1e-4) << "scan " << i;
    ASSERT_NEAR(truth[i].y, p.y, 1e-4) << "scan " << i;
    ASSERT_NEAR(angle_diff(truth[i].theta, p.theta), 0.0, 1e-5) << "scan " << i;
  }

  // `botlab-log info` reads it: three known channels, one clock (offset 0).
  const auto info = run("info --json " + out.string());
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const auto summary = nlohmann::json::parse(info.output);
  EXPECT_TRUE(summary["problems"].empty());
  ASSERT_EQ(summary["channels"].size(), 3u);
  for (const auto& c : summary["channels"]) {
    EXPECT_TRUE(c["type_known"].get<bool>()) << c["channel"];
    if (c["channel"] == channels::kLidar) {
      EXPECT_EQ(c["count"], d.scans);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Radish, RadishImport,
                         ::testing::Values(Dataset{"aces", 440, 180, 0}, Dataset{"freiburg-079", 4791, 360, 0},
                                           Dataset{"csail", 406, 361, 404}),
                         [](const ::testing::TestParamInfo<Dataset>& param_info) {
                           std::string n = param_info.param.name;
                           for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

TEST(RadishImportFacts, AcesNoReturnIsItsFiftyMetreSaturationAndMaxScansCuts) {
  REQUIRE_RADISH();
  const auto dir = test::scratch_dir("radish_aces_facts");
  const auto r = run("import-carmen " + radish("aces-corrected.log.gz").string() + " -o " + (dir / "a.log").string() +
                     " --max-scans 100 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(json["scans"], 100);
  EXPECT_EQ(json["scans_in_file"], 440);
  EXPECT_DOUBLE_EQ(json["no_return_threshold_m"].get<double>(), 50.0);
  EXPECT_LT(json["laser_offset"]["max_m"].get<double>(), 1e-9);  // laser pose = robot pose
  EXPECT_LT(json["laser_offset"]["max_rad"].get<double>(), 1e-12);
  EXPECT_EQ(json["laser_pose_is_robot_pose"], 100);
  EXPECT_EQ(json["events_by_channel"]["LIDAR"], 100);
}

// A damaged CARMEN file: every problem named FILE:LINE, the rest converted; --strict stops.
TEST(CarmenImportCli, DamagedLinesAreReportedAndTheRestConverted) {
  const auto dir = test::scratch_dir("carmen_cli_damaged");
  const auto in = dir / "damaged.log";
  {
    std::ofstream f(in);
    f << "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 h 1.0\n"
      << "FLASER 3 1.0 2.0 0 0 0 0 0 0 2.0 h 2.0\n"  // a beam missing
      << "FLASER 3 1.0 nan 3.0 0.5 0 0 0.5 0 0 3.0 h 3.0\n"
      << "WEIRD 1 2 3\n"
      << "FLASER 3 1.0 2.0 3.0 1 0 0 1 0 0 3.0 h 3.0\n"  // repeated time
      << "FLASER 3 1.0 2.0 3.0 1.5 0 0 1.5 0 0 4.0 h 4.0\n"
      << "FLASER 3 1.0 2.";  // truncated last line
  }
  const auto out = dir / "out.log";
  auto r = run("import-carmen " + in.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string file = in.string();
  EXPECT_NE(r.output.find("warning: " + file + ":2: FLASER: FLASER with 3 beams needs 14 fields, found 13"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: " + file + ":3: FLASER: 1 readings are not usable ranges"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: " + file + ":7: FLASER:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4 FLASER of 4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 of 4 repaired (1 repeated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("WEIRD 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("skipped:    2 too few fields"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));

  std::filesystem::remove(out);
  r = run("import-carmen " + in.string() + " -o " + out.string() + " --strict");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("botlab-log: error: " + file + ":2: "), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CarmenImportCli, BadOptionsAndInputsAreRefused) {
  const auto dir = test::scratch_dir("carmen_cli_bad");
  const auto in = dir / "ok.log";
  { std::ofstream(in) << "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 h 1.0\n"; }
  auto r = run("import-carmen " + in.string() + " -o " + (dir / "o.log").string() + " --odometry-noise 0.05");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--odometry-noise: expected TRANS,ROT"), std::string::npos) << r.output;
  r = run("import-carmen " + in.string() + " -o " + (dir / "o.log").string() + " --odometry-noise 0.05,-1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("rot_std_per_rad"), std::string::npos) << r.output;
  r = run("import-carmen " + in.string() + " -o " + (dir / "o.log").string() + " --no-return far");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--no-return: expected auto, none or a range"), std::string::npos) << r.output;
  const auto empty = dir / "empty.log";
  { std::ofstream(empty) << "PARAM a b 1 h 1\n"; }
  r = run("import-carmen " + empty.string() + " -o " + (dir / "o.log").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(empty.string() + ": no scan to convert"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace botlab
