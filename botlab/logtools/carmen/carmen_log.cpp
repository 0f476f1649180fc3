#include "botlab/logtools/carmen/carmen_log.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "botlab/common/text_scan.hpp"
#include "botlab/logtools/carmen/line_reader.hpp"

namespace botlab::carmen {

namespace {

constexpr int64_t kMaxBeams = 100000;  // more is a damaged count, not a laser

// Any number from_chars reads, NaN and infinities included (range readings may be NaN).
bool parse_any_number(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end;
}

// Reads the fields of one line, remembering the first problem.
class FieldReader {
 public:
  FieldReader(const std::vector<std::string_view>& tokens, std::string_view type) : tokens_(tokens), type_(type) {}

  bool ok() const { return reason_.empty(); }
  const std::string& reason() const { return reason_; }
  const std::string& message() const { return message_; }

  void fail(std::string reason, std::string message) {
    if (!ok()) return;
    reason_ = std::move(reason);
    message_ = std::string(type_) + ": " + message;
  }

  // A finite number at token `index`, named `what` in messages.
  double number(std::size_t index, const char* what) {
    double v = 0.0;
    if (!ok()) return v;
    const std::string_view t = tokens_[index];
    if (parse_double(t, v)) return v;
    double any = 0.0;
    if (parse_any_number(t, any)) {
      fail("non-finite field", std::string("field ") + std::to_string(index) + " (" + what +
                                   "): expected a finite number, found " + quoted(t));
    } else {
      fail("non-numeric field",
           std::string("field ") + std::to_string(index) + " (" + what + "): expected a number, found " + quoted(t));
    }
    return 0.0;
  }

  // A count in [min, max] at token `index`.
  int64_t count(std::size_t index, const char* what, int64_t min, int64_t max) {
    int64_t v = 0;
    if (!ok()) return v;
    const std::string_view t = tokens_[index];
    if (!parse_int64(t, v) || v < min || v > max) {
      fail("bad count", std::string("field ") + std::to_string(index) + " (" + what + "): expected an integer in [" +
                            std::to_string(min) + ", " + std::to_string(max) + "], found " + quoted(t));
    }
    return v;
  }

  Pose2 pose(std::size_t index, const char* what) {
    Pose2 p;
    const std::string name(what);
    p.x = number(index, (name + " x").c_str());
    p.y = number(index + 1, (name + " y").c_str());
    p.theta = number(index + 2, (name + " theta").c_str());
    return p;
  }

  // CARMEN's trailer `ts host logger_ts` starting at `index`.
  LineTimes times(std::size_t index) {
    LineTimes t;
    t.ipc = {number(index, "ipc_timestamp"), printed_resolution(tokens_[index])};
    t.logger = {number(index + 2, "logger_timestamp"), printed_resolution(tokens_[index + 2])};
    return t;
  }

  // True when the line has exactly `expected` fields; otherwise records why not.
  bool expect_fields(std::size_t expected, const std::string& what) {
    if (!ok()) return false;
    if (tokens_.size() == expected) return true;
    const bool fewer = tokens_.size() < expected;
    fail(fewer ? "too few fields" : "too many fields",
         what + " needs " + std::to_string(expected) + " fields, found " + std::to_string(tokens_.size()) +
             (fewer ? " (a truncated line, or a wrong beam count)"
                    : " (a wrong beam count, or two lines run together)"));
    return false;
  }

  // Range readings [first, first + n). Non-numbers fail the line; numbers that are not usable
  // ranges (NaN, infinite, negative) become NaN and are described in *flagged.
  std::vector<float> ranges(std::size_t first, std::size_t n, std::size_t& invalid, std::string& flagged) {
    std::vector<float> out(n);
    invalid = 0;
    for (std::size_t i = 0; i < n && ok(); ++i) {
      const std::string_view t = tokens_[first + i];
      double v = 0.0;
      if (!parse_any_number(t, v)) {
        fail("non-numeric field", "beam " + std::to_string(i) + " (field " + std::to_string(first + i) +
                                      "): expected a range [m], found " + quoted(t));
        break;
      }
      if (!std::isfinite(v) || v < 0.0) {
        if (invalid == 0) flagged = "beam " + std::to_string(i) + " " + quoted(t);
        ++invalid;
        out[i] = std::numeric_limits<float>::quiet_NaN();
      } else {
        out[i] = static_cast<float>(v);
      }
    }
    return out;
  }

 private:
  const std::vector<std::string_view>& tokens_;
  std::string_view type_;
  std::string reason_;
  std::string message_;
};

}  // namespace

double printed_resolution(std::string_view token) {
  if (!token.empty() && (token.front() == '+' || token.front() == '-')) token.remove_prefix(1);
  int exponent = 0;
  const std::size_t e = token.find_first_of("eE");
  if (e != std::string_view::npos) {
    int64_t ex = 0;
    if (parse_int64(token.substr(e + 1), ex) && ex > -300 && ex < 300) exponent = static_cast<int>(ex);
    token = token.substr(0, e);
  }
  const std::size_t dot = token.find('.');
  const int decimals = dot == std::string_view::npos ? 0 : static_cast<int>(token.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

double flaser_angle_step_rad(std::size_t beams) {
  if (beams == 180 || beams == 181) return kPi / 180.0;
  if (beams == 360 || beams == 361) return kPi / 360.0;
  if (beams == 400 || beams == 401) return kPi / 720.0;
  return beams > 1 ? kPi / static_cast<double>(beams - 1) : 0.0;
}

std::map<std::string, uint64_t> CarmenLog::skipped_lines_by_reason() const {
  std::map<std::string, uint64_t> out;
  for (const auto& p : problems) {
    if (p.line_skipped) ++out[p.reason];
  }
  return out;
}

std::string CarmenLog::where(int line) const { return file + ":" + std::to_string(line); }

CarmenParser::CarmenParser(std::string file_name) { log_.file = std::move(file_name); }

namespace {

// Range readings that were numbers but not usable ranges, counted while a line is read.
struct InvalidRanges {
  std::size_t count = 0;
  std::string first;  // "beam I 'TOKEN'" of the first one
};

// FLASER num_readings ranges... laser_x laser_y laser_theta odom_x odom_y odom_theta ts host logger_ts
LaserRecord read_flaser(FieldReader& f, const std::vector<std::string_view>& tokens, InvalidRanges& invalid) {
  LaserRecord r;
  r.kind = LaserRecord::Kind::kFlaser;
  if (tokens.size() < 2) {
    f.fail("too few fields", "no beam count");
    return r;
  }
  const auto n = static_cast<std::size_t>(f.count(1, "num_readings", 1, kMaxBeams));
  if (f.expect_fields(2 + n + 9, "FLASER with " + std::to_string(n) + " beams")) {
    r.ranges_m = f.ranges(2, n, invalid.count, invalid.first);
    r.laser_pose = f.pose(2 + n, "laser");
    r.robot_pose = f.pose(2 + n + 3, "odom");
    r.times = f.times(2 + n + 6);
    r.start_angle_rad = -kPi / 2.0;
    r.angle_step_rad = flaser_angle_step_rad(n);
  }
  return r;
}

// ROBOTLASER1 laser_type start_angle fov angular_resolution maximum_range accuracy
// remission_mode num_readings ranges... num_remissions remissions... laser_pose(3) robot_pose(3)
// tv rv forward_safety_dist side_safety_dist turn_axis ts host logger_ts
LaserRecord read_robotlaser1(FieldReader& f, const std::vector<std::string_view>& tokens, InvalidRanges& invalid) {
  LaserRecord r;
  r.kind = LaserRecord::Kind::kRobotLaser1;
  if (tokens.size() < 10) {
    f.fail("too few fields", "needs at least 10 fields before the ranges, found " + std::to_string(tokens.size()));
    return r;
  }
  f.count(1, "laser_type", std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  r.start_angle_rad = f.number(2, "start_angle");
  f.number(3, "fov");
  r.angle_step_rad = f.number(4, "angular_resolution");
  r.max_range_m = f.number(5, "maximum_range");
  f.number(6, "accuracy");
  f.count(7, "remission_mode", 0, std::numeric_limits<int>::max());
  const auto n = static_cast<std::size_t>(f.count(8, "num_readings", 1, kMaxBeams));
  std::size_t m = 0;
  if (f.ok() && tokens.size() > 9 + n) {
    m = static_cast<std::size_t>(f.count(9 + n, "num_remissions", 0, kMaxBeams));
  }
  if (f.expect_fields(24 + n + m,
                      "ROBOTLASER1 with " + std::to_string(n) + " beams and " + std::to_string(m) + " remissions")) {
    r.ranges_m = f.ranges(9, n, invalid.count, invalid.first);
    for (std::size_t i = 0; i < m; ++i) f.number(10 + n + i, "remission");
    const std::size_t p = 10 + n + m;
    r.laser_pose = f.pose(p, "laser");
    r.robot_pose = f.pose(p + 3, "robot");
    for (std::size_t i = 0; i < 5; ++i) f.number(p + 6 + i, "tv/rv/safety/turn_axis");
    r.times = f.times(p + 11);
  }
  return r;
}

OdometryRecord read_odom(FieldReader& f) {
  OdometryRecord r;
  if (f.expect_fields(10, "ODOM (x y theta tv rv accel ts host logger_ts)")) {
    r.pose = f.pose(1, "odom");
    f.number(4, "tv");
    f.number(5, "rv");
    f.number(6, "accel");
    r.times = f.times(7);
  }
  return r;
}

TruePoseRecord read_truepos(FieldReader& f) {
  TruePoseRecord r;
  if (f.expect_fields(10, "TRUEPOS (true_x true_y true_theta odom_x odom_y odom_theta ts host logger_ts)")) {
    r.true_pose = f.pose(1, "true");
    r.odometry_pose = f.pose(4, "odom");
    r.times = f.times(7);
  }
  return r;
}

// A message the conversion does not read: counted by name (past 100 names, a binary or garbled
// file, the rest as "(other)"), and its time trailer, when it has one, kept as an anchor.
void count_unconverted_line(CarmenLog& log, const std::vector<std::string_view>& tokens, int line_number) {
  const std::string_view type = tokens[0];
  const std::string name(type.substr(0, 40));
  ++log.not_converted[log.not_converted.size() < 100 || log.not_converted.count(name) ? name : "(other)"];
  const std::size_t n = tokens.size();
  double ipc = 0.0, logger = 0.0;
  // PARAM name value [ts] host logger_ts: older logs leave out the ts, so its value would be
  // taken for one; only the 6-field form has a time.
  const bool has_trailer = type == "PARAM" ? n == 6 : n >= 4;
  if (has_trailer && parse_double(tokens[n - 3], ipc) && parse_double(tokens[n - 1], logger)) {
    log.anchors.push_back(
        {line_number, {{ipc, printed_resolution(tokens[n - 3])}, {logger, printed_resolution(tokens[n - 1])}}});
  }
}

// Reads a converted message into its record list; false when the line is not one of them.
bool read_converted_message(CarmenLog& log, FieldReader& f, const std::vector<std::string_view>& tokens,
                            int line_number, InvalidRanges& invalid) {
  const std::string_view type = tokens[0];
  if (type == "FLASER" || type == "ROBOTLASER1") {
    LaserRecord r = type == "FLASER" ? read_flaser(f, tokens, invalid) : read_robotlaser1(f, tokens, invalid);
    r.line = line_number;
    if (f.ok()) log.lasers.push_back(std::move(r));
  } else if (type == "ODOM") {
    OdometryRecord r = read_odom(f);
    r.line = line_number;
    if (f.ok()) log.odometry.push_back(r);
  } else if (type == "TRUEPOS") {
    TruePoseRecord r = read_truepos(f);
    r.line = line_number;
    if (f.ok()) log.true_poses.push_back(r);
  } else {
    return false;
  }
  return true;
}

}  // namespace

void CarmenParser::parse_line(std::string_view line, int line_number, bool unterminated, bool truncated) {
  ++log_.lines;
  if (unterminated) log_.missing_final_newline = true;
  const std::vector<std::string_view> tokens = split_tokens(line);
  if (tokens.empty()) {
    ++log_.blank_lines;
    return;
  }
  const std::string_view type = tokens[0];
  if (type.front() == '#') {
    ++log_.comment_lines;
    return;
  }
  auto problem = [&](std::string reason, std::string message, bool skipped) {
    log_.problems.push_back({line_number, std::move(reason), std::move(message), skipped});
  };
  if (truncated) {
    problem("truncated line",
            std::string(type.substr(0, 40)) +
                ": the compressed file ends inside this line (truncated); the line is skipped",
            true);
    return;
  }

  FieldReader f(tokens, type);
  InvalidRanges invalid;
  if (!read_converted_message(log_, f, tokens, line_number, invalid)) {
    count_unconverted_line(log_, tokens, line_number);
    return;
  }

  const std::string ending = unterminated ? " (the file ends inside this line without a newline: truncated?)" : "";
  if (!f.ok()) {
    problem(f.reason(), f.message() + "; the line is skipped" + ending, true);
    return;
  }
  if (invalid.count > 0) {
    log_.invalid_ranges += invalid.count;
    problem("invalid range",
            std::string(type) + ": " + std::to_string(invalid.count) +
                " readings are not usable ranges (NaN, infinite or negative; first: " + invalid.first +
                "); written as no return",
            false);
  }
  if (unterminated) {
    problem("no final newline",
            std::string(type) + ": the file ends without a newline; this last line parsed completely and was kept",
            false);
  }
}

CarmenLog CarmenParser::finish() { return std::move(log_); }

CarmenLog parse_carmen_text(std::string_view text, const std::string& file_name) {
  CarmenParser parser(file_name);
  std::size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool unterminated = end == std::string_view::npos;
    if (unterminated) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    parser.parse_line(line, ++number, unterminated, false);
    start = end + 1;
  }
  return parser.finish();
}

CarmenLog read_carmen_log(const std::string& path) {
  LineReader reader(path);
  CarmenParser parser(path);
  TextLine line;
  while (reader.next(line)) parser.parse_line(line.text, line.number, line.unterminated, line.truncated);
  CarmenLog log = parser.finish();
  log.truncated = reader.truncated();
  const bool reported = !log.problems.empty() && log.problems.back().reason == "truncated line";
  if (log.truncated && !reported) {
    log.problems.push_back({line.number + 1, "truncated line",
                            "the compressed file ends early (truncated) after a complete line; every line before "
                            "it was read",
                            true});
  }
  return log;
}

}  // namespace botlab::carmen
