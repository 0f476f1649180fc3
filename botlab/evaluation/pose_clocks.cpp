#include "botlab/evaluation/pose_clocks.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "botlab/common/statistics.hpp"

namespace botlab::evaluation {

const char* clock_name(PoseClock clock) {
  switch (clock) {
    case PoseClock::kLogTime: return "log-time";
    case PoseClock::kLidarOffset: return "lidar-offset";
    case PoseClock::kLagCorrected: return "lag-corrected";
    case PoseClock::kRetimed: return "retimed";
  }
  return "unknown";
}

std::optional<TimestampUs> ClockOffsetCollector::median_us() const { return botlab::median_us(offsets_us_); }

namespace {

std::vector<StampedPose2> sorted_by_time(std::vector<StampedPose2> poses) {
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.utime < b.utime; });
  return poses;
}

// Poses stamped with `utime + offset_us` (in log order).
std::vector<StampedPose2> by_utime(const std::vector<LoggedPose>& poses, TimestampUs offset_us) {
  std::vector<StampedPose2> out;
  out.reserve(poses.size());
  for (const LoggedPose& p : poses) out.push_back({p.utime + offset_us, p.pose});
  return out;
}

std::vector<StampedPose2> by_log_time(const std::vector<LoggedPose>& poses) {
  std::vector<StampedPose2> out;
  out.reserve(poses.size());
  for (const LoggedPose& p : poses) out.push_back({p.log_us, p.pose});
  return out;
}

// The poses without repeats of the previous message (same utime and pose: the 2017 logs send
// each ODOMETRY message twice), so every estimate counts once.
std::vector<LoggedPose> without_repeats(const std::vector<LoggedPose>& poses) {
  std::vector<LoggedPose> out;
  out.reserve(poses.size());
  for (const LoggedPose& p : poses) {
    const bool repeat = !out.empty() && out.back().utime == p.utime && out.back().pose.x == p.pose.x &&
                        out.back().pose.y == p.pose.y && out.back().pose.theta == p.pose.theta;
    if (!repeat) out.push_back(p);
  }
  return out;
}

TimestampUs own_offset_us(const std::vector<LoggedPose>& poses) {
  ClockOffsetCollector offsets;
  for (const LoggedPose& p : poses) offsets.add(p.log_us, p.utime);
  return offsets.median_us().value_or(0);
}

}  // namespace

TruthReference prepare_truth(std::vector<LoggedPose> truth, const std::vector<LoggedPose>* odometry,
                             std::optional<TimestampUs> lidar_offset_us, const TruthTimingOptions& timing) {
  TruthReference r;
  r.truth = std::move(truth);
  r.lidar_offset_us = lidar_offset_us;
  r.own_offset_us = own_offset_us(r.truth);
  const std::vector<StampedPose2> laptop = by_utime(r.truth, r.own_offset_us);  // arrival order
  if (odometry && !odometry->empty()) {
    const std::vector<StampedPose2> motion = sorted_by_time(by_utime(*odometry, 0));
    r.lag = estimate_truth_lag(sorted_by_time(laptop), motion, timing);
    r.windowed_lags = windowed_truth_lags(sorted_by_time(laptop), motion, kWindowedLagWindowS, 0.5, timing);
    r.retimed = retime_truth(laptop, motion, timing);
    // The tracked point from the turns in place, with the best timing available.
    if (r.retimed) {
      r.tracked_point = estimate_tracked_point(sorted_by_time(r.retimed->poses), motion);
    } else if (lidar_offset_us) {
      std::vector<StampedPose2> shifted = motion;
      for (StampedPose2& p : shifted) p.utime += *lidar_offset_us;
      r.tracked_point = estimate_tracked_point(sorted_by_time(laptop), shifted);
    }
  }
  return r;
}

TrajectoryAlignment alignment_named(const std::string& name) {
  if (name == "none") return TrajectoryAlignment::kNone;
  if (name == "first-pose") return TrajectoryAlignment::kFirstPose;
  if (name == "best-fit") return TrajectoryAlignment::kBestFit;
  throw std::invalid_argument("unknown alignment '" + name + "' (none, first-pose, best-fit)");
}

const char* alignment_name(TrajectoryAlignment a) {
  switch (a) {
    case TrajectoryAlignment::kNone: return "none";
    case TrajectoryAlignment::kFirstPose: return "first-pose";
    case TrajectoryAlignment::kBestFit: return "best-fit";
  }
  return "unknown";
}

namespace {

TrajectoryAlignment applied_alignment(const CompareSettings& s) {
  return s.at_rotation_centre && s.alignment == TrajectoryAlignment::kNone ? TrajectoryAlignment::kFirstPose
                                                                           : s.alignment;
}

}  // namespace

const char* alignment_name(const CompareSettings& s) { return alignment_name(applied_alignment(s)); }

bool has_clock(const TruthReference& r, PoseClock clock) {
  switch (clock) {
    case PoseClock::kLogTime: return true;
    case PoseClock::kLidarOffset: return r.lidar_offset_us.has_value();
    case PoseClock::kLagCorrected: return r.lag.has_value();
    case PoseClock::kRetimed: return r.retimed.has_value();
  }
  return false;
}

TrajectoryErrors pose_errors(const std::vector<LoggedPose>& all_estimates, const TruthReference& r,
                             const CompareSettings& s) {
  const std::vector<LoggedPose> estimate = without_repeats(all_estimates);
  if (!has_clock(r, s.clock)) {
    throw std::invalid_argument(std::string("the ") + clock_name(s.clock) + " clock needs " +
                                (s.clock == PoseClock::kLidarOffset ? "a LIDAR channel" : "odometry that turns"));
  }
  if (s.at_rotation_centre && !r.tracked_point) {
    throw std::invalid_argument("moving the truth to the rotation centre needs odometry with turns in place");
  }
  std::vector<StampedPose2> est, truth;
  switch (s.clock) {
    case PoseClock::kLogTime:
      est = by_log_time(estimate);
      truth = by_log_time(r.truth);
      break;
    case PoseClock::kLidarOffset:
      est = by_utime(estimate, *r.lidar_offset_us);
      truth = by_utime(r.truth, r.own_offset_us);
      break;
    case PoseClock::kLagCorrected:
      est = by_utime(estimate, 0);
      truth = by_utime(r.truth, r.own_offset_us - seconds_to_us(r.lag->lag_s));
      break;
    case PoseClock::kRetimed:
      est = by_utime(estimate, 0);
      truth = r.retimed->poses;
      break;
  }
  TrajectoryCompareOptions options;
  options.max_truth_gap_s = s.max_truth_gap_s;
  options.alignment = applied_alignment(s);
  if (s.at_rotation_centre) options.truth_tracked_point = *r.tracked_point;
  return compare_trajectories(sorted_by_time(std::move(est)), sorted_by_time(std::move(truth)), options);
}

std::vector<LoggedPose> retimed_truth_at(const std::vector<LoggedPose>& estimate, const TruthReference& r,
                                         bool at_rotation_centre, double max_truth_gap_s) {
  std::vector<LoggedPose> out;
  if (!r.retimed || (at_rotation_centre && !r.tracked_point)) return out;
  const std::vector<StampedPose2> truth = sorted_by_time(r.retimed->poses);
  for (const LoggedPose& e : estimate) {
    if (const auto t = pose_at(truth, e.utime, seconds_to_us(max_truth_gap_s))) {
      out.push_back(
          {e.log_us, e.utime, at_rotation_centre ? evaluation::at_rotation_centre(*t, *r.tracked_point) : *t});
    }
  }
  return out;
}

}  // namespace botlab::evaluation
