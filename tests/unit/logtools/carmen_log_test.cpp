// The CARMEN parser: each message's fields, the beam angles CARMEN guesses for FLASER, the
// printed resolution of timestamps, and what every kind of damaged line does.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "botlab/common/input_error.hpp"
#include "botlab/logtools/carmen/carmen_log.hpp"
#include "../../support/test_paths.hpp"

namespace botlab::carmen {
namespace {

// A FLASER line with `n` beams at ranges 1.0, 1.1, ... and the given poses and time.
std::string flaser(int n, double x, double y, double theta, const std::string& ts = "12.5") {
  std::string line = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) line += " " + std::to_string(1.0 + 0.1 * i);
  const std::string pose = std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(theta);
  return line + " " + pose + " " + pose + " " + ts + " host " + ts + "\n";
}

TEST(CarmenLog, PrintedResolutionIsThePlaceOfTheLastDigit) {
  EXPECT_DOUBLE_EQ(printed_resolution("21.0199"), 1e-4);
  EXPECT_DOUBLE_EQ(printed_resolution("1134863807.658747"), 1e-6);
  EXPECT_DOUBLE_EQ(printed_resolution("1.13486e+09"), 1e4);
  EXPECT_DOUBLE_EQ(printed_resolution("7"), 1.0);
  EXPECT_DOUBLE_EQ(printed_resolution("-2.5E-3"), 1e-4);
}

TEST(CarmenLog, FlaserAngleStepsAreCarmensGuesses) {
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(180), kPi / 180.0);
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(181), kPi / 180.0);
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(360), kPi / 360.0);
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(361), kPi / 360.0);
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(401), kPi / 720.0);
  EXPECT_DOUBLE_EQ(flaser_angle_step_rad(91), kPi / 90.0);
}

TEST(CarmenLog, ReadsFlaserFields) {
  const std::string text = "FLASER 3 1.5 2.25 81.91 1 2 0.5 1.1 2.2 0.6 21.0199 pippo 21.02\n";
  const CarmenLog log = parse_carmen_text(text, "t.log");
  ASSERT_EQ(log.lasers.size(), 1u);
  const LaserRecord& r = log.lasers[0];
  EXPECT_EQ(r.kind, LaserRecord::Kind::kFlaser);
  EXPECT_EQ(r.line, 1);
  ASSERT_EQ(r.ranges_m.size(), 3u);
  EXPECT_FLOAT_EQ(r.ranges_m[0], 1.5f);
  EXPECT_FLOAT_EQ(r.ranges_m[2], 81.91f);
  EXPECT_DOUBLE_EQ(r.laser_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(r.laser_pose.theta, 0.5);
  EXPECT_DOUBLE_EQ(r.robot_pose.y, 2.2);
  EXPECT_DOUBLE_EQ(r.robot_pose.theta, 0.6);
  EXPECT_DOUBLE_EQ(r.times.ipc.value_s, 21.0199);
  EXPECT_DOUBLE_EQ(r.times.ipc.resolution_s, 1e-4);
  EXPECT_DOUBLE_EQ(r.times.logger.value_s, 21.02);
  EXPECT_DOUBLE_EQ(r.start_angle_rad, -kPi / 2);
  EXPECT_DOUBLE_EQ(r.angle_step_rad, kPi / 2);  // 3 beams: 180 deg / 2
  EXPECT_TRUE(log.problems.empty());
}

TEST(CarmenLog, ReadsRobotLaser1OdomAndTruepos) {
  const std::string text =
      "ROBOTLASER1 0 -1.5 3.0 0.01 30 0.01 0 2 4.5 5.5 2 10 20 1 2 0.1 0.9 2 0.3 0.3 0.4 0.5 0.6 0.7 5.25 h 5.26\n"
      "ODOM 1 2 0.3 0.5 0.1 0 6.5 h 6.51\n"
      "TRUEPOS 1.1 2.1 0.31 1 2 0.3 6.6 h 6.61\n";
  const CarmenLog log = parse_carmen_text(text, "t.log");
  ASSERT_TRUE(log.problems.empty()) << log.problems[0].message;
  ASSERT_EQ(log.lasers.size(), 1u);
  const LaserRecord& r = log.lasers[0];
  EXPECT_EQ(r.kind, LaserRecord::Kind::kRobotLaser1);
  EXPECT_DOUBLE_EQ(r.start_angle_rad, -1.5);
  EXPECT_DOUBLE_EQ(r.angle_step_rad, 0.01);
  EXPECT_DOUBLE_EQ(r.max_range_m, 30.0);
  ASSERT_EQ(r.ranges_m.size(), 2u);
  EXPECT_FLOAT_EQ(r.ranges_m[1], 5.5f);
  EXPECT_DOUBLE_EQ(r.laser_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(r.laser_pose.theta, 0.1);
  EXPECT_DOUBLE_EQ(r.robot_pose.x, 0.9);
  EXPECT_DOUBLE_EQ(r.robot_pose.theta, 0.3);
  EXPECT_DOUBLE_EQ(r.times.ipc.value_s, 5.25);
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_DOUBLE_EQ(log.odometry[0].pose.theta, 0.3);
  EXPECT_DOUBLE_EQ(log.odometry[0].times.ipc.value_s, 6.5);
  ASSERT_EQ(log.true_poses.size(), 1u);
  EXPECT_DOUBLE_EQ(log.true_poses[0].true_pose.x, 1.1);
  EXPECT_DOUBLE_EQ(log.true_poses[0].odometry_pose.x, 1.0);
}

TEST(CarmenLog, OtherMessagesAreCountedAndTheirTimesKeptAsAnchors) {
  const std::string text =
      "# message formats defined: PARAM SYNC ODOM FLASER\n"
      "PARAM robot_use_laser on 1134863807.658747 b21 1134863807.658743\n"
      "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "NEFF 30\n"
      "SYNC tag 3.5 h 3.5\n"
      "\n"
      "NMEAGGA 1 2 3 4.0 h 4.0\n";
  const CarmenLog log = parse_carmen_text(text, "t.log");
  EXPECT_EQ(log.lines, 7u);
  EXPECT_EQ(log.comment_lines, 1u);
  EXPECT_EQ(log.blank_lines, 1u);
  EXPECT_EQ(log.not_converted.at("PARAM"), 2u);
  EXPECT_EQ(log.not_converted.at("NEFF"), 1u);
  EXPECT_EQ(log.not_converted.at("SYNC"), 1u);
  EXPECT_EQ(log.not_converted.at("NMEAGGA"), 1u);
  EXPECT_TRUE(log.problems.empty());
  // PARAM with a full trailer, SYNC and NMEAGGA; "nohost 0" and "NEFF 30" carry no trailer.
  ASSERT_EQ(log.anchors.size(), 3u);
  EXPECT_EQ(log.anchors[0].line, 2);
  EXPECT_DOUBLE_EQ(log.anchors[0].times.ipc.value_s, 1134863807.658747);
}

// Each malformed line is reported with its line and a reason, skipped, and the lines after it
// are still read.
struct BadLine {
  const char* name;
  std::string line;
  const char* reason;
  const char* message_part;
};

void PrintTo(const BadLine& bad, std::ostream* os) { *os << bad.name; }

class MalformedLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(MalformedLine, IsReportedAndSkippedAndTheRestIsRead) {
  const BadLine& bad = GetParam();
  const std::string text = flaser(3, 0, 0, 0, "1.0") + bad.line + flaser(3, 1, 0, 0, "3.0");
  const CarmenLog log = parse_carmen_text(text, "bad.log");
  ASSERT_EQ(log.problems.size(), 1u) << bad.name;
  const LineProblem& p = log.problems[0];
  EXPECT_EQ(p.line, 2);
  EXPECT_TRUE(p.line_skipped);
  EXPECT_EQ(p.reason, bad.reason) << p.message;
  EXPECT_NE(p.message.find(bad.message_part), std::string::npos) << p.message;
  ASSERT_EQ(log.lasers.size(), 2u);
  EXPECT_EQ(log.lasers[1].line, 3);
  EXPECT_EQ(log.skipped_lines_by_reason().at(bad.reason), 1u);
  EXPECT_EQ(log.where(p.line), "bad.log:2");
}

INSTANTIATE_TEST_SUITE_P(
    CarmenLog, MalformedLine,
    ::testing::Values(
        BadLine{"truncated", "FLASER 3 1.0 1.1 1.2 0 0 0 0 0\n", "too few fields", "needs 14 fields, found 10"},
        BadLine{"beam count too large", "FLASER 4 1.0 1.1 1.2 0 0 0 0 0 0 2.0 h 2.0\n", "too few fields",
                "FLASER with 4 beams"},
        BadLine{"beam count too small", "FLASER 2 1.0 1.1 1.2 0 0 0 0 0 0 2.0 h 2.0\n", "too many fields",
                "needs 13 fields, found 14"},
        BadLine{"non-numeric range", "FLASER 3 1.0 abc 1.2 0 0 0 0 0 0 2.0 h 2.0\n", "non-numeric field",
                "beam 1 (field 3): expected a range [m], found 'abc'"},
        BadLine{"NaN pose", "FLASER 3 1.0 1.1 1.2 nan 0 0 0 0 0 2.0 h 2.0\n", "non-finite field", "laser x"},
        BadLine{"non-numeric time", "FLASER 3 1.0 1.1 1.2 0 0 0 0 0 0 2.0x h 2.0\n", "non-numeric field",
                "ipc_timestamp"},
        BadLine{"beam count not a number", "FLASER three 1.0 1.1 1.2 0 0 0 0 0 0 2.0 h 2.0\n", "bad count",
                "num_readings"},
        BadLine{"zero beams", "FLASER 0 0 0 0 0 0 0 2.0 h 2.0\n", "bad count", "num_readings"},
        BadLine{"odom short", "ODOM 1 2 0.3 0 0 2.0 h 2.0\n", "too few fields", "ODOM"},
        BadLine{"odom inf", "ODOM 1 inf 0.3 0 0 0 2.0 h 2.0\n", "non-finite field", "odom y"},
        BadLine{"robotlaser remissions",
                "ROBOTLASER1 0 -1.5 3 0.01 30 0.01 0 2 4.5 5.5 3 1 1 0 0 0 0 0 0 0 0 0 0 0 2 h 2\n", "too few fields",
                "3 remissions"}),
    [](const ::testing::TestParamInfo<BadLine>& param_info) {
      std::string n = param_info.param.name;
      for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

TEST(CarmenLog, UnusableRangeReadingsAreKeptAsNanAndReported) {
  const std::string text = "FLASER 4 1.0 nan -0.5 inf 0 0 0 0 0 0 2.0 h 2.0\n";
  const CarmenLog log = parse_carmen_text(text, "t.log");
  ASSERT_EQ(log.lasers.size(), 1u);
  EXPECT_FLOAT_EQ(log.lasers[0].ranges_m[0], 1.0f);
  EXPECT_TRUE(std::isnan(log.lasers[0].ranges_m[1]));
  EXPECT_TRUE(std::isnan(log.lasers[0].ranges_m[2]));
  EXPECT_TRUE(std::isnan(log.lasers[0].ranges_m[3]));
  EXPECT_EQ(log.invalid_ranges, 3u);
  ASSERT_EQ(log.problems.size(), 1u);
  EXPECT_FALSE(log.problems[0].line_skipped);
  EXPECT_EQ(log.problems[0].reason, "invalid range");
  EXPECT_NE(log.problems[0].message.find("beam 1 'nan'"), std::string::npos) << log.problems[0].message;
  EXPECT_TRUE(log.skipped_lines_by_reason().empty());
}

TEST(CarmenLog, LastLineWithoutNewline) {
  // Complete: kept, with a warning.
  CarmenLog log = parse_carmen_text(flaser(2, 0, 0, 0, "1.0") + "ODOM 1 2 0.3 0 0 0 2.0 h 2.0", "t.log");
  EXPECT_TRUE(log.missing_final_newline);
  EXPECT_EQ(log.odometry.size(), 1u);
  ASSERT_EQ(log.problems.size(), 1u);
  EXPECT_FALSE(log.problems[0].line_skipped);
  EXPECT_EQ(log.problems[0].reason, "no final newline");
  // Cut inside: skipped, and the message says the file may be truncated.
  log = parse_carmen_text(flaser(2, 0, 0, 0, "1.0") + "FLASER 2 1.0 1.1 0 0", "t.log");
  EXPECT_EQ(log.lasers.size(), 1u);
  ASSERT_EQ(log.problems.size(), 1u);
  EXPECT_TRUE(log.problems[0].line_skipped);
  EXPECT_EQ(log.problems[0].line, 2);
  EXPECT_NE(log.problems[0].message.find("truncated?"), std::string::npos) << log.problems[0].message;
}

std::string write_gzip(const std::filesystem::path& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  EXPECT_NE(f, nullptr);
  EXPECT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string many_scans(int n) {
  std::string text = "PARAM robot_use_laser on 0.5 h 0.5\n";
  for (int i = 0; i < n; ++i) text += flaser(180, 0.01 * i, 0, 0, std::to_string(1.0 + 0.2 * i));
  return text;
}

TEST(CarmenLog, ReadsPlainAndGzipFilesAlike) {
  const auto dir = test::scratch_dir("carmen_gzip");
  const std::string text = many_scans(50);
  write_bytes(dir / "plain.log", text);
  write_gzip(dir / "packed.log.gz", text);
  write_gzip(dir / "packed_without_suffix", text);
  const CarmenLog plain = read_carmen_log((dir / "plain.log").string());
  for (const char* name : {"packed.log.gz", "packed_without_suffix"}) {
    const CarmenLog packed = read_carmen_log((dir / name).string());
    ASSERT_EQ(packed.lasers.size(), 50u) << name;
    EXPECT_EQ(packed.lines, plain.lines);
    EXPECT_FALSE(packed.truncated);
    EXPECT_TRUE(packed.problems.empty());
    EXPECT_EQ(packed.lasers.back().ranges_m, plain.lasers.back().ranges_m);
  }
}

TEST(CarmenLog, TruncatedGzipKeepsEveryCompleteLine) {
  const auto dir = test::scratch_dir("carmen_gzip_cut");
  const std::string bytes = write_gzip(dir / "full.log.gz", many_scans(200));
  write_bytes(dir / "cut.log.gz", bytes.substr(0, bytes.size() / 2));
  const CarmenLog log = read_carmen_log((dir / "cut.log.gz").string());
  EXPECT_TRUE(log.truncated);
  EXPECT_GT(log.lasers.size(), 20u);
  EXPECT_LT(log.lasers.size(), 200u);
  ASSERT_FALSE(log.problems.empty());
  const LineProblem& last = log.problems.back();
  EXPECT_EQ(last.reason, "truncated line");
  EXPECT_TRUE(last.line_skipped);
  EXPECT_EQ(last.line, static_cast<int>(log.lines));
  // Every scan read is complete: the lines before the cut are whole.
  for (const auto& r : log.lasers) EXPECT_EQ(r.ranges_m.size(), 180u);
}

TEST(CarmenLog, CorruptGzipStopsWithTheFileNamed) {
  const auto dir = test::scratch_dir("carmen_gzip_bad");
  std::string bytes = write_gzip(dir / "full.log.gz", many_scans(200));
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 64; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  const auto path = (dir / "corrupt.log.gz").string();
  write_bytes(path, bytes);
  try {
    read_carmen_log(path);
    FAIL() << "a corrupt stream must not be read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("corrupt compressed data"), std::string::npos) << e.what();
  }
}

TEST(CarmenLog, MissingFileIsAnInputError) { EXPECT_THROW(read_carmen_log("/nonexistent/dir/x.log.gz"), InputError); }

}  // namespace
}  // namespace botlab::carmen
