#pragma once
// CARMEN text logs (the format of the Radish data sets) as plain records, with no LCM.
//
// One message per line, fields separated by white space, every message ending with
// `ipc_timestamp ipc_hostname logger_timestamp` (seconds). The messages read here:
//   FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta  ts host logger_ts
//       front laser, old format: n ranges [m], the laser pose and the robot (odometry) pose.
//       Beam angles are not in the line; CARMEN guesses them from n
//       (carmen_laser_guess_angle_increment in CARMEN's readlog.c): the first beam at -90 deg
//       (the robot's right), counter-clockwise steps of 1 deg for 180/181 beams, 0.5 deg for
//       360/361, 0.25 deg for 400/401, otherwise 180 deg / (n - 1).
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
//       n r_1 .. r_n m e_1 .. e_m  laser_x laser_y laser_theta robot_x robot_y robot_theta
//       tv rv forward_safety side_safety turn_axis  ts host logger_ts
//       (angles [rad], counter-clockwise in the laser frame: beam i at start + i * resolution)
//   ODOM x y theta tv rv accel  ts host logger_ts
//   TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta  ts host logger_ts (simulators)
// Every other message type (PARAM, SYNC, NEFF, RLASER, RAWLASER*, NMEA*, ...) is counted by
// name and skipped; `#` lines are comments.
//
// What a malformed line does (each problem is reported as `FILE:LINE: what was expected`):
//  - skipped, counted by reason: a field count that does not match the message's format
//    (a truncated line, a wrong beam count, extra fields), a pose, timestamp or count field
//    that is not a finite number, a beam count that is not a positive integer;
//  - kept, the reading flagged: a range reading that is a number but not a usable range
//    (NaN, infinite, negative) is stored as NaN and reported; the conversion writes it as
//    no return.
// Stopping the whole import (unreadable or corrupt files, no scans) is the caller's decision.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::carmen {

// A timestamp as printed: its value and the place value of its last printed digit (the
// resolution: "21.0199" -> 1e-4 s, "1.13486e+09" -> 1e4 s), so coarse clocks can be told apart.
struct PrintedTime {
  double value_s = 0.0;
  double resolution_s = 0.0;
};

// Both CARMEN clocks of a line: the message's own (ipc) time and the logger's.
struct LineTimes {
  PrintedTime ipc;
  PrintedTime logger;
};

struct LaserRecord {
  enum class Kind { kFlaser, kRobotLaser1 };
  Kind kind = Kind::kFlaser;
  int line = 0;
  std::vector<float> ranges_m;   // as read; NaN where the reading was not a usable range
  double start_angle_rad = 0.0;  // first beam, counter-clockwise in the laser frame
  double angle_step_rad = 0.0;   // between consecutive beams, counter-clockwise
  double max_range_m = 0.0;      // ROBOTLASER1's maximum_range; 0 for FLASER (not given)
  Pose2 laser_pose;              // corrected or odometry, as the log holds it
  Pose2 robot_pose;
  LineTimes times;
};

struct OdometryRecord {
  int line = 0;
  Pose2 pose;
  LineTimes times;
};

struct TruePoseRecord {
  int line = 0;
  Pose2 true_pose;
  Pose2 odometry_pose;
  LineTimes times;
};

// Any other line that ends in CARMEN's `ts host logger_ts` trailer: its times bound the times
// of the lines after it (used only to place coarse timestamps; see timestamp_repair.hpp).
struct ClockAnchor {
  int line = 0;
  LineTimes times;
};

struct LineProblem {
  int line = 0;
  std::string reason;        // short, for counting: "truncated line", "non-numeric field", ...
  std::string message;       // the full explanation (without FILE:LINE:)
  bool line_skipped = true;  // false: the line was kept, a reading flagged
};

struct CarmenLog {
  std::string file;                               // for messages
  std::vector<LaserRecord> lasers;                // FLASER and ROBOTLASER1, in file order
  std::vector<OdometryRecord> odometry;           // ODOM, in file order
  std::vector<TruePoseRecord> true_poses;         // TRUEPOS, in file order
  std::vector<ClockAnchor> anchors;               // other timestamped lines, in file order
  std::map<std::string, uint64_t> not_converted;  // message type -> lines skipped unread
  std::vector<LineProblem> problems;              // in file order
  uint64_t lines = 0;
  uint64_t comment_lines = 0;
  uint64_t blank_lines = 0;
  uint64_t invalid_ranges = 0;  // readings stored as NaN
  bool truncated = false;       // the compressed input ended early
  bool missing_final_newline = false;

  std::map<std::string, uint64_t> skipped_lines_by_reason() const;
  std::string where(int line) const;  // "FILE:LINE"
};

// Parses a CARMEN log line by line. Feed every line in order, then take the result.
class CarmenParser {
 public:
  explicit CarmenParser(std::string file_name);
  // `unterminated`: the file ends inside this line; `truncated`: because the input was cut.
  void parse_line(std::string_view line, int line_number, bool unterminated = false, bool truncated = false);
  CarmenLog finish();

 private:
  CarmenLog log_;
};

// The whole of `text` (e.g. a test's log); lines are numbered from 1.
CarmenLog parse_carmen_text(std::string_view text, const std::string& file_name);

// Reads a plain or gzip-compressed file. Throws InputError when it cannot be read or its
// compressed data is corrupt; a truncated stream is recorded (log.truncated) and its partial
// last line reported.
CarmenLog read_carmen_log(const std::string& path);

// The resolution of a printed number: the place value of its last digit ("0.25" -> 0.01,
// "7" -> 1, "1.5e+03" -> 100). Used for timestamps.
double printed_resolution(std::string_view token);

// CARMEN's guess of the angle between consecutive FLASER beams [rad] for n beams.
double flaser_angle_step_rad(std::size_t beams);

}  // namespace botlab::carmen
