#pragma once
// Putting a logged pose estimate and a logged truth on one clock. The logs carry two clocks
// (robot: LIDAR, ODOMETRY, SLAM_POSE utimes; laptop: TRUE_POSE utime and every log event
// timestamp), and the truth's laptop times are its arrival times, which lag its measurements by a
// varying amount (truth_timing.hpp). Four ways to put estimate and truth on one clock, applied
// alike to every estimate:
//   kLogTime:      both by their log event timestamps (an estimate's is when it was published).
//   kLidarOffset:  estimate time = its utime + the LIDAR channel's median (log timestamp - utime);
//                  truth time = its utime + its own median offset (0 when, as in most logs, the
//                  truth's utime is the laptop clock; the offcenter log stamps it otherwise).
//   kLagCorrected: robot clock: estimate time = its utime; truth time = laptop time - a constant
//                  lag fitted on the heading rates of the truth and ODOMETRY.
//   kRetimed:      robot clock: estimate time = its utime; truth re-timed by frame index
//                  (retime_truth against ODOMETRY).
// Options common to all: the truth's tracked point moved to the rotation centre (the point
// found from ODOMETRY's turns in place, truth aligned at the first pose), and the longest truth
// gap interpolated over (estimates inside longer gaps are skipped and counted).
// Reading the log is the caller's (botlab/apps/slam_node/pose_log_rms.hpp); this is plain data.
#include <optional>
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/evaluation/trajectory_comparison.hpp"
#include "botlab/evaluation/truth_timing.hpp"

namespace botlab::evaluation {

enum class PoseClock { kLogTime, kLidarOffset, kLagCorrected, kRetimed };
constexpr PoseClock kPoseClocks[] = {PoseClock::kLogTime, PoseClock::kLidarOffset, PoseClock::kLagCorrected,
                                     PoseClock::kRetimed};
const char* clock_name(PoseClock clock);  // "log-time", "lidar-offset", "lag-corrected", "retimed"

// One logged pose message with both of its times.
struct LoggedPose {
  TimestampUs log_us = 0;  // log event timestamp
  TimestampUs utime = 0;   // the message's own utime
  Pose2 pose;
};

// The median clock offset (log timestamp - utime) of a channel's samples (botlab/common/statistics.hpp:
// the mean of the two middle values for an even count); nullopt without samples.
class ClockOffsetCollector {
 public:
  void add(TimestampUs log_us, TimestampUs utime) { offsets_us_.push_back(log_us - utime); }
  std::optional<TimestampUs> median_us() const;

 private:
  std::vector<TimestampUs> offsets_us_;
};

// A truth channel prepared for every clock: what its timing and tracked point are, found once
// from the data (the odometry may be absent: then only kLogTime and kLidarOffset exist).
struct TruthReference {
  std::vector<LoggedPose> truth;
  std::optional<TimestampUs> lidar_offset_us;
  TimestampUs own_offset_us = 0;           // the truth's median (log timestamp - utime)
  std::optional<LagFit> lag;               // laptop time - robot time of the same motion
  std::vector<WindowedLag> windowed_lags;  // kWindowedLagWindowS windows every 0.5 s: is the lag constant?
  std::optional<RetimedTruth> retimed;
  std::optional<Point2> tracked_point;  // from the odometry's turns in place
};
constexpr double kWindowedLagWindowS = 3.0;

// `truth` in log order; `odometry` (robot clock, log order) may be null; `lidar_offset_us` is the
// LIDAR channel's median (log timestamp - utime), when the log has one.
TruthReference prepare_truth(std::vector<LoggedPose> truth, const std::vector<LoggedPose>* odometry,
                             std::optional<TimestampUs> lidar_offset_us, const TruthTimingOptions& timing = {});
bool has_clock(const TruthReference& reference, PoseClock clock);

struct CompareSettings {
  PoseClock clock = PoseClock::kLidarOffset;
  TrajectoryAlignment alignment = TrajectoryAlignment::kNone;
  // The truth moved from its tracked point to the rotation centre; the truth frame was zeroed at
  // the tracked point, so an alignment of kNone becomes kFirstPose.
  bool at_rotation_centre = false;
  double max_truth_gap_s = TrajectoryCompareOptions{}.max_truth_gap_s;
};

TrajectoryAlignment alignment_named(const std::string& name);  // none, first-pose, best-fit; else invalid_argument
const char* alignment_name(TrajectoryAlignment alignment);     // "none", "first-pose", "best-fit"
const char* alignment_name(const CompareSettings& settings);   // the alignment applied

// Errors of `estimate` against the reference under `settings`, each message counted once
// (repeats of the previous message, same utime and pose, are dropped: the 2017 logs send each
// ODOMETRY message twice). The residuals are the compared estimates in time order on the chosen clock,
// each with the truth interpolated at its time there. Throws std::invalid_argument when the
// reference lacks that clock (has_clock) or the tracked point.
TrajectoryErrors pose_errors(const std::vector<LoggedPose>& estimate, const TruthReference& reference,
                             const CompareSettings& settings);

// What an estimator equal to the retimed truth would score: the retimed truth (moved to the
// rotation centre when asked) at the times of `estimate`, with its utimes and log timestamps.
// Empty without a retimed truth.
std::vector<LoggedPose> retimed_truth_at(const std::vector<LoggedPose>& estimate, const TruthReference& reference,
                                         bool at_rotation_centre, double max_truth_gap_s);

}  // namespace botlab::evaluation
