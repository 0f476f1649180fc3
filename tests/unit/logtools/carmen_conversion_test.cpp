// CARMEN logs converted into BotLab data, on logs written here: angles, no-return readings,
// one clock, TRUE_POSE = the corrected poses, odometry at every scan, raw-odometry logs, and
// the LCM log written from it read back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "botlab/common/input_error.hpp"
#include "botlab/logtools/carmen/carmen_conversion.hpp"
#include "botlab/logtools/carmen/carmen_import.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/log_file.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "../../support/test_paths.hpp"

namespace botlab::carmen {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string pose_text(const Pose2& p) { return num(p.x) + " " + num(p.y) + " " + num(p.theta); }

// A corrected log: a PARAM block, scans of `beams` rays on a path, each scan followed by the
// corrected log's re-inserted ODOM line stamped 0, as in the Radish files.
struct CorrectedLog {
  std::string text;
  std::vector<Pose2> poses;
  std::vector<double> times_s;
};

std::string fixed_time(int /*scan*/, double t) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", t);
  return buf;
}

CorrectedLog corrected_log(int scans, int beams, std::string (*time_text)(int, double) = fixed_time,
                           const std::string& params = "PARAM robot_use_laser on nohost 0\n") {
  CorrectedLog log;
  log.text = "# message formats defined: PARAM SYNC ODOM FLASER\n" + params;
  Pose2 p{3.0, -2.0, 1.0};
  for (int i = 0; i < scans; ++i) {
    const double t = 20.0 + 0.5 * i;
    const std::string ts = time_text(i, t);
    std::string line = "FLASER " + std::to_string(beams);
    for (int b = 0; b < beams; ++b) {
      const double r = b == 1 ? 81.91 : 1.0 + 0.01 * b + 0.1 * i;  // beam 1: no return
      line += " " + num(r);
    }
    line += " " + pose_text(p) + " " + pose_text(p) + " " + ts + " pippo " + ts + "\n";
    log.text += "ODOM " + pose_text(p) + " 0 0 0 " + ts + " pippo " + ts + "\n";
    log.text += line;
    log.text += "ODOM " + pose_text(p) + " 0 0 0 0 pippo 0\nNEFF 30\n";
    log.poses.push_back(p);
    log.times_s.push_back(t);
    // Forward, backward, turning on the spot, in turn.
    const double step = i % 3 == 0 ? 0.6 : (i % 3 == 1 ? -0.3 : 0.0);
    p = {p.x + step * std::cos(p.theta), p.y + step * std::sin(p.theta), wrap_angle(p.theta + 0.2 * ((i % 5) - 2))};
  }
  return log;
}

CarmenImportOptions zero_noise() {
  CarmenImportOptions o;
  o.noise.trans_std_per_m = 0.0;
  o.noise.rot_std_per_rad = 0.0;
  return o;
}

TEST(CarmenConversion, CorrectedLogGivesScansTruePosesAndSynthesizedOdometry) {
  const CorrectedLog in = corrected_log(30, 181);
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(in.text, "c.log"), zero_noise());
  ASSERT_EQ(out.scans.size(), 30u);
  EXPECT_EQ(out.summary.odometry_source, "synthesized");
  EXPECT_NE(out.summary.odometry_reason.find("not a time series"), std::string::npos) << out.summary.odometry_reason;
  ASSERT_EQ(out.true_poses.size(), 30u);
  ASSERT_EQ(out.odometry.size(), 30u);
  for (std::size_t i = 0; i < 30; ++i) {
    const OutputScan& s = out.scans[i];
    EXPECT_EQ(s.utime, seconds_to_us(in.times_s[i]));
    // TRUE_POSE is the corrected pose, at the scan's instant.
    EXPECT_EQ(out.true_poses[i].utime, s.utime);
    EXPECT_NEAR(distance(out.true_poses[i].pose, in.poses[i]), 0.0, 1e-8);
    EXPECT_NEAR(angle_diff(out.true_poses[i].pose.theta, in.poses[i].theta), 0.0, 1e-8);
    // Odometry at every scan's instant; without noise it is the corrected trajectory.
    EXPECT_EQ(out.odometry[i].utime, s.utime);
    EXPECT_NEAR(distance(out.odometry[i].pose, in.poses[i]), 0.0, 1e-8);
    EXPECT_NEAR(angle_diff(out.odometry[i].pose.theta, in.poses[i].theta), 0.0, 1e-8);
    // Clockwise angles in [0, 2 pi): the first beam (robot's right, -90 deg ccw) at +90 deg
    // clockwise, the middle one straight ahead, the last (left) at 270 deg.
    ASSERT_EQ(s.thetas_rad.size(), 181u);
    EXPECT_NEAR(s.thetas_rad[0], kPi / 2, 1e-6);
    EXPECT_NEAR(s.thetas_rad[90], 0.0, 1e-6);
    EXPECT_NEAR(s.thetas_rad[91], 2 * kPi - kPi / 180, 1e-5);
    EXPECT_NEAR(s.thetas_rad[180], 1.5 * kPi, 1e-5);
    for (float th : s.thetas_rad) {
      EXPECT_GE(th, 0.0f);
      EXPECT_LT(th, static_cast<float>(2 * kPi));
    }
    EXPECT_EQ(s.ranges_m[1], 0.0f);  // 81.91 m: no return
    EXPECT_NEAR(s.ranges_m[0], 1.0 + 0.1 * static_cast<double>(i), 1e-5);
  }
  EXPECT_EQ(out.summary.no_return_rays, 30u);
  EXPECT_EQ(out.summary.not_converted.at("ODOM"), 60u);
  EXPECT_EQ(out.summary.not_converted.at("NEFF"), 30u);
  EXPECT_DOUBLE_EQ(out.summary.span_s, 14.5);
}

TEST(CarmenConversion, NoiseMovesOdometryButNotTheTruth) {
  const CorrectedLog in = corrected_log(30, 20);
  CarmenImportOptions o;  // 5 %, 5 %
  const ConvertedLog a = convert_carmen_log(parse_carmen_text(in.text, "c.log"), o);
  const ConvertedLog b = convert_carmen_log(parse_carmen_text(in.text, "c.log"), o);
  o.seed = 2;
  const ConvertedLog c = convert_carmen_log(parse_carmen_text(in.text, "c.log"), o);
  EXPECT_GT(distance(a.odometry.back().pose, a.true_poses.back().pose), 1e-4);
  EXPECT_EQ(a.odometry.back().pose.x, b.odometry.back().pose.x);
  EXPECT_NE(a.odometry.back().pose.x, c.odometry.back().pose.x);
  EXPECT_NEAR(distance(a.true_poses.back().pose, in.poses.back()), 0.0, 1e-8);
}

TEST(CarmenConversion, SaturationValueIsNoReturn) {
  // aces-like: readings clipped at 50 m.
  std::string text;
  for (int i = 0; i < 20; ++i) {
    text += "FLASER 4 50.0 3.5 50 12.25 0 0 0 0 0 0 " + num(1.0 + i) + " h " + num(1.0 + i) + "\n";
  }
  CarmenImportOptions o;
  ConvertedLog out = convert_carmen_log(parse_carmen_text(text, "a.log"), o);
  EXPECT_DOUBLE_EQ(out.summary.no_return_threshold_m, 50.0);
  EXPECT_EQ(out.summary.no_return_rays, 40u);
  EXPECT_EQ(out.scans[0].ranges_m, (std::vector<float>{0.0f, 3.5f, 0.0f, 12.25f}));
  // Readings that reach the largest one in a continuum are not a saturation value.
  text.clear();
  for (int i = 0; i < 20; ++i) {
    text += "FLASER 3 9.99 " + num(9.0 + 0.04 * i) + " 2 0 0 0 0 0 0 " + num(1.0 + i) + " h " + num(1.0 + i) + "\n";
  }
  out = convert_carmen_log(parse_carmen_text(text, "a.log"), o);
  EXPECT_DOUBLE_EQ(out.summary.no_return_threshold_m, kCarmenFlaserMaxRangeM);
  EXPECT_EQ(out.summary.no_return_rays, 0u);
  // A fixed threshold.
  o.no_return = CarmenImportOptions::NoReturn::kFixed;
  o.no_return_range_m = 9.5;
  out = convert_carmen_log(parse_carmen_text(text, "a.log"), o);
  EXPECT_EQ(out.summary.no_return_rays, 20u + 7u);  // 9.99 each scan, and 9.52 .. 9.76
}

TEST(CarmenConversion, UnusableReadingsAreWrittenAsNoReturn) {
  const std::string text =
      "FLASER 3 nan 1.5 -2 0 0 0 0 0 0 1.0 h 1.0\n"
      "FLASER 3 inf nan nan 0 0 0 0 0 0 2.0 h 2.0\n";
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(text, "n.log"), CarmenImportOptions{});
  ASSERT_EQ(out.scans.size(), 2u);
  EXPECT_EQ(out.scans[0].ranges_m, (std::vector<float>{0.0f, 1.5f, 0.0f}));
  EXPECT_EQ(out.summary.invalid_rays, 5u);
  EXPECT_EQ(out.summary.scans_without_returns, 1u);
  ASSERT_EQ(out.summary.problems.size(), 2u);
  EXPECT_EQ(out.summary.problems[0].rfind("n.log:1: FLASER: 2 readings", 0), 0u) << out.summary.problems[0];
}

TEST(CarmenConversion, CoarseRepeatedTimestampsAreRepairedInFileOrder) {
  // csail-like: six significant digits print the first nine scans' times as 1.13486e+09 and
  // the last three as 1.13487e+09; a PARAM line before them has a precise time.
  const CorrectedLog in = corrected_log(
      12, 10, [](int i, double) { return std::string(i < 9 ? "1.13486e+09" : "1.13487e+09"); },
      "PARAM robot_use_laser on 1134863807.658747 b21 1134863807.658743\n");
  const std::string& text = in.text;
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(text, "cs.log"), CarmenImportOptions{});
  ASSERT_EQ(out.scans.size(), 12u);
  for (std::size_t i = 1; i < out.scans.size(); ++i) ASSERT_LT(out.scans[i - 1].utime, out.scans[i].utime);
  const StreamTiming& t = out.summary.timing.at(0);
  EXPECT_EQ(t.repair.repeated, 10u);
  EXPECT_EQ(t.repair.groups, 2u);
  // The first nine scans lie after the precise PARAM time and before 1134865000 s, where the
  // printed digits change.
  EXPECT_GE(us_to_seconds(out.scans[0].utime), 1134863807.658747 - 1e-6);
  EXPECT_LT(us_to_seconds(out.scans[8].utime), 1134865000.0);
  EXPECT_GE(us_to_seconds(out.scans[9].utime), 1134865000.0);
  // Poses and odometry follow their scans' repaired times.
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(out.true_poses[i].utime, out.scans[i].utime);
    EXPECT_EQ(out.odometry[i].utime, out.scans[i].utime);
  }
}

// A raw log: ODOM lines at 20 Hz with their own times, FLASER with the odometry pose, and
// TRUEPOS lines (as a simulator writes).
std::string raw_log(int seconds, const Pose2& mount) {
  std::string text;
  for (int k = 0; k <= seconds * 20; ++k) {
    const double t = 100.0 + 0.05 * k;
    const Pose2 odom{0.1 * (t - 100.0), 0.0, 0.01 * (t - 100.0)};
    text += "ODOM " + pose_text(odom) + " 0.1 0.01 0 " + num(t) + " h " + num(t) + "\n";
    const Pose2 truth{odom.x * 1.02, 0.01, odom.theta};
    text += "TRUEPOS " + pose_text(truth) + " " + pose_text(odom) + " " + num(t) + " h " + num(t) + "\n";
    if (k % 4 == 2) {  // a scan at 5 Hz, between two ODOM lines
      const double ts = t + 0.013;
      const Pose2 at{0.1 * (ts - 100.0), 0.0, 0.01 * (ts - 100.0)};
      const Pose2 laser = at.compose(mount);
      text += "FLASER 3 1 2 3 " + pose_text(laser) + " " + pose_text(at) + " " + num(ts) + " h " + num(ts) + "\n";
    }
  }
  return text;
}

TEST(CarmenConversion, RawOdometryLogUsesItsOwnOdometry) {
  const std::string text = raw_log(10, {});
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(text, "raw.log"), CarmenImportOptions{});
  EXPECT_EQ(out.summary.odometry_source, "logged");
  EXPECT_NE(out.summary.odometry_reason.find("time series"), std::string::npos);
  EXPECT_EQ(out.scans.size(), 50u);
  // Every ODOM line plus one pose at every scan's instant, strictly increasing in time.
  EXPECT_EQ(out.odometry.size(), 201u + 50u);
  for (std::size_t i = 1; i < out.odometry.size(); ++i) ASSERT_LT(out.odometry[i - 1].utime, out.odometry[i].utime);
  for (const OutputScan& s : out.scans) {
    const auto it = std::find_if(out.odometry.begin(), out.odometry.end(),
                                 [&](const StampedPose2& p) { return p.utime == s.utime; });
    ASSERT_NE(it, out.odometry.end()) << "no odometry at scan time " << s.utime;
    EXPECT_NEAR(it->pose.x, 0.1 * (us_to_seconds(s.utime) - 100.0), 1e-6);
  }
  // The ODOM lines are taken unchanged (no noise is added to real odometry).
  EXPECT_NEAR(out.odometry.front().pose.x, 0.0, 1e-12);
  EXPECT_NEAR(out.odometry.back().pose.x, 1.0, 1e-9);
  // TRUE_POSE from TRUEPOS.
  EXPECT_EQ(out.true_poses.size(), 201u);
  EXPECT_NEAR(out.true_poses.back().pose.x, 1.02, 1e-9);
  EXPECT_EQ(out.summary.true_pose_source, "the log's TRUEPOS lines");
  // Forcing synthesized odometry on the same log ignores the ODOM lines.
  CarmenImportOptions o;
  o.odometry = CarmenImportOptions::OdometrySource::kSynthesized;
  const ConvertedLog synth = convert_carmen_log(parse_carmen_text(text, "raw.log"), o);
  EXPECT_EQ(synth.odometry.size(), 50u);
}

TEST(CarmenConversion, LaserMountingIsMeasuredAndPosesDescribeTheLaser) {
  const Pose2 mount{0.2, 0.05, 0.1};
  const std::string text = raw_log(5, mount);
  const ConvertedLog laser = convert_carmen_log(parse_carmen_text(text, "raw.log"), CarmenImportOptions{});
  EXPECT_NEAR(laser.summary.laser_offset_max_m, std::hypot(0.2, 0.05), 1e-6);
  EXPECT_NEAR(laser.summary.laser_offset_median.theta, 0.1, 1e-6);
  // ODOM lines moved to the laser: each lies on the laser's track, so the poses at the scan
  // times and the ODOM poses around them agree.
  const StampedPose2& first_odom = laser.odometry.front();
  EXPECT_NEAR(first_odom.pose.x, 0.2 * std::cos(0.0) - 0.05 * std::sin(0.0), 1e-6);
  EXPECT_NEAR(first_odom.pose.theta, 0.1, 1e-6);
  CarmenImportOptions o;
  o.pose = CarmenImportOptions::PoseReference::kRobot;
  const ConvertedLog robot = convert_carmen_log(parse_carmen_text(text, "raw.log"), o);
  EXPECT_NEAR(robot.odometry.front().pose.x, 0.0, 1e-9);
  EXPECT_EQ(robot.summary.pose_reference, "robot");
}

TEST(CarmenConversion, MaxScansStopsEarly) {
  CarmenImportOptions o;
  o.max_scans = 7;
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(corrected_log(30, 5).text, "c.log"), o);
  EXPECT_EQ(out.scans.size(), 7u);
  EXPECT_EQ(out.summary.scans_in_file, 30u);
  EXPECT_EQ(out.odometry.size(), 7u);
  const ConvertedLog raw = convert_carmen_log(parse_carmen_text(raw_log(10, {}), "raw.log"), o);
  EXPECT_EQ(raw.scans.size(), 7u);
  EXPECT_LE(raw.odometry.back().utime, raw.scans.back().utime);
}

TEST(CarmenConversion, RobotLaser1IsPreferredAndUsesItsOwnAngles) {
  const std::string text =
      "FLASER 2 1 1 0 0 0 0 0 0 1.0 h 1.0\n"
      "ROBOTLASER1 0 -0.5 1.0 0.5 30 0.01 0 3 4 35 5 0 0 0 0 0 0 0 0 0 0 0 0 1.0 h 1.0\n";
  const ConvertedLog out = convert_carmen_log(parse_carmen_text(text, "r.log"), CarmenImportOptions{});
  EXPECT_EQ(out.summary.laser_message, "ROBOTLASER1");
  EXPECT_EQ(out.summary.not_converted.at("FLASER"), 1u);
  ASSERT_EQ(out.scans.size(), 1u);
  EXPECT_NEAR(out.scans[0].thetas_rad[0], 0.5, 1e-6);  // -0.5 ccw = 0.5 clockwise
  EXPECT_NEAR(out.scans[0].thetas_rad[1], 0.0, 1e-6);
  EXPECT_NEAR(out.scans[0].thetas_rad[2], 2 * kPi - 0.5, 1e-6);
  EXPECT_EQ(out.scans[0].ranges_m, (std::vector<float>{4.0f, 0.0f, 5.0f}));  // 35 >= maximum_range 30
}

TEST(CarmenConversion, NoScansAndStrictModeStop) {
  try {
    convert_carmen_log(parse_carmen_text("ODOM 1 2 3 0 0 0 1 h 1\nFLASER 3 1 2\n", "e.log"), CarmenImportOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.log: no scan to convert"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("too few fields 1"), std::string::npos) << e.what();
  }
  CarmenImportOptions strict;
  strict.strict = true;
  const std::string text = corrected_log(5, 5).text + "FLASER 5 1 2 3\n";
  EXPECT_NO_THROW(convert_carmen_log(parse_carmen_text(text, "s.log"), CarmenImportOptions{}));
  try {
    convert_carmen_log(parse_carmen_text(text, "s.log"), strict);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 23);
    EXPECT_NE(std::string(e.what()).find("--strict"), std::string::npos);
  }
}

TEST(CarmenImport, WrittenLogReadsBackInTimeOrderWithOneClock) {
  const CorrectedLog in = corrected_log(25, 181);
  const ConvertedLog converted = convert_carmen_log(parse_carmen_text(in.text, "c.log"), zero_noise());
  const auto dir = test::scratch_dir("carmen_write");
  const std::string path = (dir / "out.log").string();
  CarmenImportResult result;
  write_converted_log(converted, path, result);
  EXPECT_EQ(result.events, 75u);
  EXPECT_GT(result.output_bytes, 0u);
  std::vector<LogProblem> problems;
  const auto events = read_log_file(path, &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(events.size(), 75u);
  TimestampUs last = 0;
  std::size_t scan = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const LogEvent& e = events[i];
    EXPECT_GE(e.timestamp_us, last);
    last = e.timestamp_us;
    // At each instant: TRUE_POSE, ODOMETRY, LIDAR.
    const char* expected[3] = {channels::kTruePose, channels::kOdometry, channels::kLidar};
    EXPECT_EQ(e.channel, expected[i % 3]);
    if (e.channel == channels::kLidar) {
      lcmtypes::lidar_t msg;
      ASSERT_GT(msg.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      EXPECT_EQ(msg.utime, e.timestamp_us);
      EXPECT_EQ(msg.num_ranges, 181);
      for (int k = 0; k < msg.num_ranges; ++k) {
        EXPECT_EQ(msg.times[static_cast<std::size_t>(k)], msg.utime);
        EXPECT_EQ(msg.intensities[static_cast<std::size_t>(k)], 0.0f);
      }
      EXPECT_EQ(msg.ranges, converted.scans[scan].ranges_m);
      ++scan;
    } else {
      lcmtypes::pose_xyt_t msg;
      ASSERT_GT(msg.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      EXPECT_EQ(msg.utime, e.timestamp_us);
      EXPECT_NEAR(msg.x, in.poses[i / 3].x, 1e-5);
      EXPECT_NEAR(msg.theta, in.poses[i / 3].theta, 1e-6);
    }
  }
}

}  // namespace
}  // namespace botlab::carmen
