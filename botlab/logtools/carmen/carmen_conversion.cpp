#include "botlab/logtools/carmen/carmen_conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "botlab/common/input_error.hpp"
#include "botlab/common/statistics.hpp"

namespace botlab::carmen {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint64_t kMinSaturationReadings = 10;
constexpr double kSaturationGapM = 1.0;
constexpr uint64_t kSaturationDominance = 10;
constexpr double kLoggedOdometryIncreasingFraction = 0.99;
constexpr std::size_t kMaxProblemMessages = 10000;  // a garbage file must not flood the summary

const PrintedTime& clock_of(const LineTimes& t, CarmenImportOptions::Clock clock) {
  return clock == CarmenImportOptions::Clock::kIpc ? t.ipc : t.logger;
}

// For each line number, the latest lower time bound (value - resolution / 2) of any
// timestamped line before it.
class LowerBounds {
 public:
  LowerBounds(const CarmenLog& log, CarmenImportOptions::Clock clock) {
    auto add = [&](int line, const LineTimes& t) {
      const PrintedTime& p = clock_of(t, clock);
      entries_.push_back({line, p.value_s - 0.5 * p.resolution_s});
    };
    for (const auto& r : log.lasers) add(r.line, r.times);
    for (const auto& r : log.odometry) add(r.line, r.times);
    for (const auto& r : log.true_poses) add(r.line, r.times);
    for (const auto& r : log.anchors) add(r.line, r.times);
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.line < b.line; });
    double running = -kInf;
    for (auto& e : entries_) {
      running = std::max(running, e.bound_s);
      e.bound_s = running;
    }
  }
  double before(int line) const {
    auto it =
        std::lower_bound(entries_.begin(), entries_.end(), line, [](const Entry& e, int l) { return e.line < l; });
    return it == entries_.begin() ? -kInf : std::prev(it)->bound_s;
  }

 private:
  struct Entry {
    int line;
    double bound_s;
  };
  std::vector<Entry> entries_;
};

template <class Record>
StreamTiming repair_stream(const std::string& name, const std::vector<const Record*>& records,
                           const LowerBounds& bounds, CarmenImportOptions::Clock clock,
                           std::vector<TimestampUs>& utimes) {
  std::vector<TimedReading> readings;
  readings.reserve(records.size());
  for (const Record* r : records) readings.push_back({clock_of(r->times, clock), bounds.before(r->line)});
  StreamTiming timing;
  timing.stream = name;
  timing.records = records.size();
  timing.repair = repair_timestamps(readings);
  utimes = std::move(timing.repair.utimes);
  timing.repair.utimes.clear();
  return timing;
}

// The log's saturation value (see CarmenImportOptions::no_return), or +inf.
double saturation_value(const std::vector<const LaserRecord*>& scans) {
  double max_reading = -kInf;
  for (const LaserRecord* s : scans) {
    for (float r : s->ranges_m) {
      if (std::isfinite(r)) max_reading = std::max(max_reading, static_cast<double>(r));
    }
  }
  if (!std::isfinite(max_reading)) return kInf;
  uint64_t at_max = 0, just_below = 0;
  for (const LaserRecord* s : scans) {
    for (float r : s->ranges_m) {
      if (!std::isfinite(r)) continue;
      const double v = static_cast<double>(r);
      at_max += v == max_reading;
      just_below += v < max_reading && v >= max_reading - kSaturationGapM;
    }
  }
  // A sensor's clipping value stands out: many readings exactly at it, few just below it.
  if (at_max < kMinSaturationReadings || at_max <= kSaturationDominance * just_below) return kInf;
  return max_reading;
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// The parse's counts and problems; with options.strict, throws at the first problem.
void summarize_parse(const CarmenLog& log, const CarmenImportOptions& options, ImportSummary& s) {
  s.input = log.file;
  s.truncated = log.truncated;
  s.lines = log.lines;
  s.comment_lines = log.comment_lines;
  s.blank_lines = log.blank_lines;
  s.not_converted = log.not_converted;
  s.skipped_by_reason = log.skipped_lines_by_reason();
  s.problem_count = log.problems.size();
  for (const auto& p : log.problems) {
    if (s.problems.size() >= kMaxProblemMessages) break;
    s.problems.push_back(log.where(p.line) + ": " + p.message);
  }
  if (options.strict && !log.problems.empty()) {
    throw InputError(log.file, log.problems.front().line,
                     log.problems.front().message + " (--strict: " + std::to_string(log.problems.size()) +
                         " problems in the input)");
  }
}

struct SelectedScans {
  LaserRecord::Kind kind = LaserRecord::Kind::kFlaser;
  std::vector<const LaserRecord*> scans;  // of that kind, in file order, at most options.max_scans
};

// Which laser message is converted (the other is counted as not converted), and its lines.
// Throws InputError when there is none.
SelectedScans select_scans(const CarmenLog& log, const CarmenImportOptions& options, ImportSummary& s) {
  uint64_t flaser = 0, robotlaser = 0;
  for (const auto& r : log.lasers) (r.kind == LaserRecord::Kind::kFlaser ? flaser : robotlaser)++;
  SelectedScans selected;
  if (options.laser == CarmenImportOptions::LaserMessage::kRobotLaser1 ||
      (options.laser == CarmenImportOptions::LaserMessage::kAuto && robotlaser > 0)) {
    selected.kind = LaserRecord::Kind::kRobotLaser1;
  }
  const LaserRecord::Kind kind = selected.kind;
  s.laser_message = kind == LaserRecord::Kind::kFlaser ? "FLASER" : "ROBOTLASER1";
  const uint64_t other = kind == LaserRecord::Kind::kFlaser ? robotlaser : flaser;
  if (other > 0) s.not_converted[kind == LaserRecord::Kind::kFlaser ? "ROBOTLASER1" : "FLASER"] += other;
  std::vector<const LaserRecord*>& scans = selected.scans;
  for (const auto& r : log.lasers) {
    if (r.kind == kind) scans.push_back(&r);
  }
  s.scans_in_file = scans.size();
  if (options.max_scans > 0 && scans.size() > options.max_scans) scans.resize(options.max_scans);
  if (scans.empty()) {
    std::string why = s.laser_message + " lines: none could be read";
    if (!s.skipped_by_reason.empty()) {
      why += " (skipped lines:";
      for (const auto& [reason, n] : s.skipped_by_reason) why += " " + reason + " " + std::to_string(n);
      why += ")";
    }
    throw InputError(log.file, 0, "no scan to convert: " + why);
  }
  s.scans = scans.size();
  return selected;
}

// The range at or beyond which a reading is no return (+inf: none), and its rule in words.
double no_return_threshold(const SelectedScans& selected, const CarmenImportOptions& options, ImportSummary& s) {
  double threshold = kInf;
  switch (options.no_return) {
    case CarmenImportOptions::NoReturn::kAuto: {
      const double saturation = saturation_value(selected.scans);
      threshold = std::min(kCarmenFlaserMaxRangeM, saturation);
      s.no_return_rule = std::isfinite(saturation) && saturation < kCarmenFlaserMaxRangeM
                             ? "auto: the log's saturation value " + format_number(saturation) + " m"
                             : "auto: CARMEN's FLASER maximum range, 80 m";
      if (selected.kind == LaserRecord::Kind::kRobotLaser1) s.no_return_rule += ", or the line's maximum_range";
      break;
    }
    case CarmenImportOptions::NoReturn::kFixed:
      threshold = options.no_return_range_m;
      s.no_return_rule = "fixed: " + format_number(threshold) + " m";
      break;
    case CarmenImportOptions::NoReturn::kNone: s.no_return_rule = "none"; break;
  }
  s.no_return_threshold_m = threshold;
  return threshold;
}

// BotLab's clockwise sensor angle in [0, 2 pi) of a beam at counter-clockwise angle `ccw_rad`.
float clockwise_theta(double ccw_rad) {
  double cw = std::fmod(-ccw_rad, 2.0 * kPi);
  if (cw < 0.0) cw += 2.0 * kPi;
  float theta = static_cast<float>(cw);
  if (theta >= static_cast<float>(2.0 * kPi)) theta = 0.0f;
  return theta;
}

// One laser line as a BotLab scan: unusable readings and readings at or beyond `no_return_m`
// written as 0, beams counted in the summary.
OutputScan convert_scan(const LaserRecord& r, TimestampUs utime, double no_return_m, ImportSummary& s) {
  OutputScan scan;
  scan.utime = utime;
  scan.line = r.line;
  const std::size_t n = r.ranges_m.size();
  scan.ranges_m.resize(n);
  scan.thetas_rad.resize(n);
  ++s.beams[n];
  bool any_return = false;
  for (std::size_t b = 0; b < n; ++b) {
    const float range = r.ranges_m[b];
    float written = range;
    if (!std::isfinite(range)) {
      ++s.invalid_rays;
      written = 0.0f;
    } else {
      s.max_reading_m = std::max(s.max_reading_m, static_cast<double>(range));
      if (range == 0.0f) {
        ++s.zero_rays;
      } else if (static_cast<double>(range) >= no_return_m) {
        ++s.no_return_rays;
        written = 0.0f;
      }
    }
    any_return = any_return || written > 0.0f;
    scan.ranges_m[b] = written;
    scan.thetas_rad[b] = clockwise_theta(r.start_angle_rad + static_cast<double>(b) * r.angle_step_rad);
  }
  s.rays += n;
  s.scans_without_returns += !any_return;
  return scan;
}

// Converts every selected scan into out.scans and returns each scan's reference pose (laser or
// robot, per options.pose); the laser's mounting on the robot is measured into the summary.
std::vector<Pose2> convert_scans(const SelectedScans& selected, const std::vector<TimestampUs>& scan_utimes,
                                 double threshold, const CarmenImportOptions& options, ConvertedLog& out) {
  ImportSummary& s = out.summary;
  const bool laser_reference = options.pose == CarmenImportOptions::PoseReference::kLaser;
  s.pose_reference = laser_reference ? "laser" : "robot";
  std::vector<Pose2> reference;
  reference.reserve(selected.scans.size());
  std::vector<double> offset_x, offset_y, offset_theta;
  for (std::size_t i = 0; i < selected.scans.size(); ++i) {
    const LaserRecord& r = *selected.scans[i];
    const double line_limit = selected.kind == LaserRecord::Kind::kRobotLaser1 && r.max_range_m > 0.0 &&
                                      options.no_return == CarmenImportOptions::NoReturn::kAuto
                                  ? std::min(threshold, r.max_range_m)
                                  : threshold;
    out.scans.push_back(convert_scan(r, scan_utimes[i], line_limit, s));
    s.laser_pose_is_robot_pose += r.laser_pose.x == r.robot_pose.x && r.laser_pose.y == r.robot_pose.y &&
                                  r.laser_pose.theta == r.robot_pose.theta;
    const Pose2 offset = r.robot_pose.between(r.laser_pose);
    offset_x.push_back(offset.x);
    offset_y.push_back(offset.y);
    offset_theta.push_back(wrap_angle(offset.theta));
    s.laser_offset_max_m = std::max(s.laser_offset_max_m, std::hypot(offset.x, offset.y));
    s.laser_offset_max_rad = std::max(s.laser_offset_max_rad, std::fabs(wrap_angle(offset.theta)));
    reference.push_back((laser_reference ? r.laser_pose : r.robot_pose).wrapped());
  }
  s.laser_offset_median = {median(offset_x).value_or(0.0), median(offset_y).value_or(0.0),
                           median(offset_theta).value_or(0.0)};
  return reference;
}

// Whether the odometry is the log's own ODOM lines (true) or synthesized, with the reason.
bool use_logged_odometry(const CarmenLog& log, const CarmenImportOptions& options, ImportSummary& s) {
  bool logged = options.odometry == CarmenImportOptions::OdometrySource::kLogged;
  if (options.odometry == CarmenImportOptions::OdometrySource::kAuto) {
    uint64_t increasing = 0, non_positive = 0;
    for (std::size_t i = 0; i < log.odometry.size(); ++i) {
      const double t = clock_of(log.odometry[i].times, options.clock).value_s;
      non_positive += !(t > 0.0);
      if (i > 0) increasing += t > clock_of(log.odometry[i - 1].times, options.clock).value_s;
    }
    const std::size_t pairs = log.odometry.size() > 0 ? log.odometry.size() - 1 : 0;
    if (log.odometry.size() < 2) {
      s.odometry_reason =
          "auto: the log has no ODOM time series (" + std::to_string(log.odometry.size()) + " ODOM lines)";
    } else if (non_positive > 0 ||
               static_cast<double>(increasing) < kLoggedOdometryIncreasingFraction * static_cast<double>(pairs)) {
      s.odometry_reason = "auto: the ODOM lines are not a time series (" + std::to_string(pairs - increasing) + " of " +
                          std::to_string(pairs) + " times do not increase, " + std::to_string(non_positive) +
                          " are <= 0): a corrected log";
    } else {
      logged = true;
      s.odometry_reason = "auto: the log's ODOM lines form a time series (" + std::to_string(increasing) + " of " +
                          std::to_string(pairs) + " times increase)";
    }
  } else {
    s.odometry_reason = logged ? "--odometry logged" : "--odometry synthesized";
  }
  s.odometry_source = logged ? "logged" : "synthesized";
  return logged;
}

// A corrected log: the reference poses are the truth, odometry is synthesized from them with
// seeded noise; the log's ODOM and TRUEPOS lines are not converted.
void synthesize_poses(const CarmenLog& log, const std::vector<TimestampUs>& scan_utimes,
                      const std::vector<Pose2>& reference, const CarmenImportOptions& options, ConvertedLog& out) {
  ImportSummary& s = out.summary;
  if (!log.odometry.empty()) s.not_converted["ODOM"] += log.odometry.size();
  if (!log.true_poses.empty()) s.not_converted["TRUEPOS"] += log.true_poses.size();
  const std::vector<Pose2> odometry = synthesize_odometry(reference, options.noise, options.seed);
  for (std::size_t i = 0; i < scan_utimes.size(); ++i) {
    out.true_poses.push_back({scan_utimes[i], reference[i]});
    out.odometry.push_back({scan_utimes[i], odometry[i]});
  }
  const bool laser_reference = options.pose == CarmenImportOptions::PoseReference::kLaser;
  s.true_pose_source = "the corrected " + std::string(laser_reference ? "laser" : "robot") + " pose of each scan";
}

// The log's odometry: ODOM lines (moved to the reported pose with `mount`) and the scans' own
// poses at the scan times, merged by time; ODOM wins an exact tie. TRUEPOS lines, when there
// are any, are the reference poses.
void logged_poses(const CarmenLog& log, const std::vector<TimestampUs>& scan_utimes,
                  const std::vector<Pose2>& reference, const Pose2& mount, const LowerBounds& bounds,
                  const CarmenImportOptions& options, ConvertedLog& out) {
  ImportSummary& s = out.summary;
  std::vector<const OdometryRecord*> odom;
  for (const auto& r : log.odometry) odom.push_back(&r);
  std::vector<TimestampUs> odom_utimes;
  s.timing.push_back(repair_stream("odometry", odom, bounds, options.clock, odom_utimes));
  const TimestampUs last_scan = scan_utimes.back();
  std::vector<StampedPose2> merged;
  std::size_t a = 0, b = 0;
  while (a < odom.size() || b < scan_utimes.size()) {
    const bool take_odom = b >= scan_utimes.size() || (a < odom.size() && odom_utimes[a] <= scan_utimes[b]);
    if (take_odom) {
      if (odom_utimes[a] <= last_scan || options.max_scans == 0) {
        merged.push_back({odom_utimes[a], odom[a]->pose.compose(mount).wrapped()});
      }
      ++a;
    } else {
      if (merged.empty() || merged.back().utime != scan_utimes[b]) merged.push_back({scan_utimes[b], reference[b]});
      ++b;
    }
  }
  out.odometry = std::move(merged);
  std::vector<const TruePoseRecord*> truth;
  for (const auto& r : log.true_poses) truth.push_back(&r);
  if (truth.empty()) {
    s.true_pose_source = "none: the log's poses are its odometry, and it has no TRUEPOS lines";
    return;
  }
  std::vector<TimestampUs> truth_utimes;
  s.timing.push_back(repair_stream("true poses", truth, bounds, options.clock, truth_utimes));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (options.max_scans > 0 && truth_utimes[i] > last_scan) break;
    out.true_poses.push_back({truth_utimes[i], truth[i]->true_pose.compose(mount).wrapped()});
  }
  s.true_pose_source = "the log's TRUEPOS lines";
}

// The scans' time span and median period.
void summarize_scan_times(const std::vector<TimestampUs>& scan_utimes, ImportSummary& s) {
  s.span_s = us_to_seconds(scan_utimes.back() - scan_utimes.front());
  std::vector<double> periods;
  for (std::size_t i = 1; i < scan_utimes.size(); ++i)
    periods.push_back(us_to_seconds(scan_utimes[i] - scan_utimes[i - 1]));
  s.median_scan_period_s = median(periods).value_or(0.0);
}

}  // namespace

void CarmenImportOptions::check() const {
  noise.check();
  if (no_return == NoReturn::kFixed && !(std::isfinite(no_return_range_m) && no_return_range_m > 0.0)) {
    throw std::invalid_argument("no_return_range_m must be a finite number > 0, got " +
                                std::to_string(no_return_range_m));
  }
}

ConvertedLog convert_carmen_log(const CarmenLog& log, const CarmenImportOptions& options) {
  options.check();
  ConvertedLog out;
  ImportSummary& s = out.summary;
  summarize_parse(log, options, s);
  const SelectedScans selected = select_scans(log, options, s);

  const LowerBounds bounds(log, options.clock);
  s.clock = options.clock == CarmenImportOptions::Clock::kIpc ? "ipc" : "logger";
  std::vector<TimestampUs> scan_utimes;
  s.timing.push_back(repair_stream("scans", selected.scans, bounds, options.clock, scan_utimes));

  const double threshold = no_return_threshold(selected, options, s);
  const std::vector<Pose2> reference = convert_scans(selected, scan_utimes, threshold, options, out);
  const bool laser_reference = options.pose == CarmenImportOptions::PoseReference::kLaser;
  const Pose2 mount = laser_reference ? s.laser_offset_median : Pose2{};  // robot pose -> reported pose

  const bool logged = use_logged_odometry(log, options, s);
  s.seed = options.seed;
  s.noise = options.noise;
  if (logged) {
    logged_poses(log, scan_utimes, reference, mount, bounds, options, out);
  } else {
    synthesize_poses(log, scan_utimes, reference, options, out);
  }
  s.odometry_poses = out.odometry.size();
  s.true_poses = out.true_poses.size();
  s.first_pose = !out.true_poses.empty() ? out.true_poses.front().pose : reference.front();
  summarize_scan_times(scan_utimes, s);
  return out;
}

}  // namespace botlab::carmen
