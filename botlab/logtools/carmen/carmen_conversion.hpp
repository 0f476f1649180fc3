#pragma once
// A CARMEN log (plain records, carmen_log.hpp) converted into BotLab's data: lidar scans,
// reference poses and odometry, each with one clock. No LCM here; carmen_import.hpp writes
// the result as a BotLab log.
//
// What the output holds (see README.md in this folder):
//  - scans: one per FLASER (or ROBOTLASER1) line, in file order. Angles are BotLab's
//    clockwise sensor angles in [0, 2 pi): a beam at counter-clockwise angle phi in the laser
//    frame gets theta = -phi mod 2 pi. Every ray's time is the scan's time (the Radish scans
//    keep only one instant). Readings at or beyond the no-return threshold, and readings that
//    were not usable ranges (NaN, infinite, negative), are written as range 0, BotLab's "no
//    return".
//  - poses: with `pose = kLaser` (default) the laser's pose (FLASER's x y theta), which is
//    where the scan is measured from and so what a SLAM estimate with the lidar at the robot
//    origin describes; with kRobot the robot pose (odom_x ...), for `slam --lidar-pose`.
//  - reference poses (TRUE_POSE): the scans' poses when the log is corrected (synthesized
//    odometry); TRUEPOS lines when the odometry is the log's own; none otherwise.
//  - odometry: synthesized from the reference poses with seeded noise (odometry_noise.hpp),
//    one pose at every scan's time, starting at the first reference pose; or the log's own
//    ODOM lines plus the scans' poses at the scan times, so that odometry exists at every scan.
//  - times: the CARMEN timestamps (ipc by default) as microseconds, repaired per stream
//    (timestamp_repair.hpp) so that each stream strictly increases in file order.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/logtools/carmen/carmen_log.hpp"
#include "botlab/logtools/carmen/odometry_noise.hpp"
#include "botlab/logtools/carmen/timestamp_repair.hpp"

namespace botlab::carmen {

// CARMEN's maximum range for FLASER lasers (readlog.c gives FLASER scans maximum_range 80 m);
// SICK LMS lasers report no return as 81.91 m.
inline constexpr double kCarmenFlaserMaxRangeM = 80.0;

struct CarmenImportOptions {
  enum class OdometrySource { kAuto, kSynthesized, kLogged };
  enum class Clock { kIpc, kLogger };
  enum class LaserMessage { kAuto, kFlaser, kRobotLaser1 };
  enum class PoseReference { kLaser, kRobot };
  enum class NoReturn { kAuto, kNone, kFixed };

  // kAuto: the log's ODOM lines when they form a time series (positive times, at least 99 % of
  // consecutive ones increasing); otherwise synthesized (a corrected log's ODOM lines are its
  // corrected poses, re-inserted with time 0 after every scan).
  OdometrySource odometry = OdometrySource::kAuto;
  OdometryNoiseOptions noise;  // synthesized odometry (default 5 % of translation and rotation)
  uint64_t seed = 1;           // synthesized odometry's random generator
  std::size_t max_scans = 0;   // convert only the first K scans (0: all)
  // kAuto: readings >= min(80 m, the log's saturation value) are no return, where the
  // saturation value is the largest reading when at least 10 readings equal it and they
  // outnumber the readings within 1 m below it more than ten to one (a clipping value, not the
  // far end of a continuum: aces has 620 readings at 50.0 m and 14 in [49, 50) m);
  // ROBOTLASER1 readings >= the line's maximum_range too.
  // kFixed: readings >= no_return_range_m. kNone: only unusable readings.
  NoReturn no_return = NoReturn::kAuto;
  double no_return_range_m = kCarmenFlaserMaxRangeM;  // kFixed [m]
  Clock clock = Clock::kIpc;
  LaserMessage laser = LaserMessage::kAuto;  // kAuto: ROBOTLASER1 when the log has any
  PoseReference pose = PoseReference::kLaser;
  bool strict = false;  // any problem in the input stops the conversion

  void check() const;  // throws std::invalid_argument naming the field
};

struct OutputScan {
  TimestampUs utime = 0;
  int line = 0;
  std::vector<float> ranges_m;    // 0: no return
  std::vector<float> thetas_rad;  // clockwise, [0, 2 pi)
};

struct StreamTiming {
  std::string stream;  // "scans", "odometry", "true poses"
  uint64_t records = 0;
  TimestampRepair repair;  // (utimes not kept here)
};

struct ImportSummary {
  std::string input;
  bool compressed = false;
  bool truncated = false;
  uint64_t lines = 0;
  uint64_t comment_lines = 0;
  uint64_t blank_lines = 0;
  std::map<std::string, uint64_t> not_converted;  // message type -> lines
  std::map<std::string, uint64_t> skipped_by_reason;
  std::vector<std::string> problems;  // "FILE:LINE: ..." in file order, the first 10000
  uint64_t problem_count = 0;         // all of them

  std::string laser_message;  // "FLASER" or "ROBOTLASER1"
  uint64_t scans_in_file = 0;
  uint64_t scans = 0;                     // converted
  std::map<std::size_t, uint64_t> beams;  // beams per scan -> scans
  double max_reading_m = 0.0;
  std::string no_return_rule;
  double no_return_threshold_m = 0.0;  // +inf when none
  uint64_t rays = 0;
  uint64_t no_return_rays = 0;  // at or beyond the threshold, written as 0
  uint64_t invalid_rays = 0;    // NaN / infinite / negative, written as 0
  uint64_t zero_rays = 0;       // logged as 0
  uint64_t scans_without_returns = 0;

  std::string pose_reference;             // "laser" or "robot"
  uint64_t laser_pose_is_robot_pose = 0;  // scans whose laser and robot pose fields are equal
  double laser_offset_max_m = 0.0;        // max |position of laser pose in robot pose's frame|
  double laser_offset_max_rad = 0.0;      // max |heading difference|
  Pose2 laser_offset_median;              // per component, robot frame

  std::string odometry_source;  // "synthesized" or "logged"
  std::string odometry_reason;
  OdometryNoiseOptions noise;
  uint64_t seed = 0;
  uint64_t odometry_poses = 0;
  uint64_t true_poses = 0;
  std::string true_pose_source;
  Pose2 first_pose;  // the first reference (or odometry) pose: slam --initial-pose

  std::string clock;  // "ipc" or "logger"
  std::vector<StreamTiming> timing;
  double span_s = 0.0;  // first to last scan
  double median_scan_period_s = 0.0;
};

struct ConvertedLog {
  std::vector<OutputScan> scans;
  std::vector<StampedPose2> true_poses;
  std::vector<StampedPose2> odometry;
  ImportSummary summary;
};

// Throws InputError (naming the file) when the log has no scan to convert, or, with
// options.strict, at the first problem.
ConvertedLog convert_carmen_log(const CarmenLog& log, const CarmenImportOptions& options);

}  // namespace botlab::carmen
