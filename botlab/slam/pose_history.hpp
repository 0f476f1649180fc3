#pragma once
// A short time series of poses (odometry, or a logged pose channel) queried at arbitrary times
// by interpolation: scans are paired with poses this way, ray by ray.
// Input checks, all counted and survivable:
//  - a repeat of the newest pose (same utime, same values: the 2017 logs send each odometry
//    message twice) is dropped as a duplicate; any other pose not later than the newest one, or
//    with non-finite values, is dropped as out of order;
//  - a gap longer than max_gap_s between consecutive poses is counted (and interpolated over);
//  - with repair_jumps, a step implying more than max_speed_mps or max_turn_rate_radps is a
//    jump (an odometry reset or a glitch): it is counted and removed, i.e. treated as no motion,
//    by re-anchoring every later pose onto the pose before the jump.
#include <cstdint>
#include <deque>
#include <optional>

#include "botlab/common/pose2.hpp"

namespace botlab::slam {

struct PoseHistoryOptions {
  double max_gap_s = 0.5;
  bool repair_jumps = true;
  double max_speed_mps = 2.0;  // a differential-drive MBot does well under 1 m/s
  double max_turn_rate_radps = 10.0;
  double min_jump_check_dt_s = 0.02;  // steps shorter than this are judged as if this long
  double keep_s = 10.0;               // poses older than the newest by more are forgotten
  double max_extrapolation_s = 0.25;  // at() holds the newest pose this long past it

  void check() const;
};

struct PoseHistoryCounters {
  uint64_t added = 0;
  uint64_t duplicates = 0;
  uint64_t out_of_order = 0;
  uint64_t gaps = 0;
  uint64_t jumps = 0;
};

class PoseHistory {
 public:
  explicit PoseHistory(PoseHistoryOptions options = {});

  enum class AddResult { kAdded, kDuplicate, kOutOfOrder, kAddedAfterGap, kJumpRepaired };
  AddResult add(const StampedPose2& pose);

  bool empty() const { return poses_.empty(); }
  TimestampUs earliest_utime() const { return poses_.front().utime; }
  TimestampUs newest_utime() const { return poses_.back().utime; }
  // The pose at time t: interpolated between neighbours, the newest pose for t up to
  // max_extrapolation_s past it; nullopt before the earliest pose or farther ahead.
  std::optional<Pose2> at(TimestampUs t) const;

  const PoseHistoryCounters& counters() const { return counters_; }

 private:
  PoseHistoryOptions options_;
  std::deque<StampedPose2> poses_;  // repaired poses, strictly increasing utime
  std::optional<StampedPose2> last_raw_;
  Pose2 repair_;  // repaired = repair_ ∘ raw
  PoseHistoryCounters counters_;
};

}  // namespace botlab::slam
