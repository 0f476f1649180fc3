#include "botlab/slam/pose_history.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::slam {

void PoseHistoryOptions::check() const {
  for (double v : {max_gap_s, max_speed_mps, max_turn_rate_radps, min_jump_check_dt_s, keep_s, max_extrapolation_s}) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("pose history: limits must be finite and >= 0");
    }
  }
}

PoseHistory::PoseHistory(PoseHistoryOptions options) : options_(options) { options_.check(); }

PoseHistory::AddResult PoseHistory::add(const StampedPose2& pose) {
  if (last_raw_ && pose.utime == last_raw_->utime && pose.pose.x == last_raw_->pose.x &&
      pose.pose.y == last_raw_->pose.y && pose.pose.theta == last_raw_->pose.theta) {
    ++counters_.duplicates;
    return AddResult::kDuplicate;
  }
  if (!std::isfinite(pose.pose.x) || !std::isfinite(pose.pose.y) || !std::isfinite(pose.pose.theta) ||
      (last_raw_ && pose.utime <= last_raw_->utime)) {
    ++counters_.out_of_order;
    return AddResult::kOutOfOrder;
  }
  AddResult result = AddResult::kAdded;
  if (last_raw_) {
    const double dt_s = us_to_seconds(pose.utime - last_raw_->utime);
    if (dt_s > options_.max_gap_s) {
      ++counters_.gaps;
      result = AddResult::kAddedAfterGap;
    }
    const double judged_dt_s = std::max(dt_s, options_.min_jump_check_dt_s);
    const Pose2 step = last_raw_->pose.between(pose.pose);
    if (options_.repair_jumps && (std::hypot(step.x, step.y) > options_.max_speed_mps * judged_dt_s ||
                                  std::abs(wrap_angle(step.theta)) > options_.max_turn_rate_radps * judged_dt_s)) {
      ++counters_.jumps;
      // Re-anchor so the repaired pose equals the previous repaired pose.
      repair_ = poses_.back().pose.compose(pose.pose.inverse());
      result = AddResult::kJumpRepaired;
    }
  }
  last_raw_ = pose;
  poses_.push_back({pose.utime, repair_.compose(pose.pose).wrapped()});
  ++counters_.added;
  const TimestampUs horizon = pose.utime - seconds_to_us(options_.keep_s);
  while (poses_.size() > 2 && poses_[1].utime < horizon) poses_.pop_front();
  return result;
}

std::optional<Pose2> PoseHistory::at(TimestampUs t) const {
  if (poses_.empty() || t < poses_.front().utime) return std::nullopt;
  if (t >= poses_.back().utime) {
    if (t - poses_.back().utime > seconds_to_us(options_.max_extrapolation_s)) return std::nullopt;
    return poses_.back().pose;
  }
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), t,
                                      [](TimestampUs v, const StampedPose2& p) { return v < p.utime; });
  const auto before = after - 1;
  const double fraction = static_cast<double>(t - before->utime) / static_cast<double>(after->utime - before->utime);
  return interpolate(before->pose, after->pose, fraction);
}

}  // namespace botlab::slam
