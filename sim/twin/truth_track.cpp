#include "sim/twin/truth_track.hpp"

#include <algorithm>

namespace botlab::sim::twin {

std::optional<Pose2> interpolate(const std::vector<StampedPose2>& samples, TimestampUs utime) {
  if (samples.empty()) return std::nullopt;
  if (utime <= samples.front().utime) return samples.front().pose;
  if (utime >= samples.back().utime) return samples.back().pose;
  const auto after = std::upper_bound(samples.begin(), samples.end(), utime,
                                      [](TimestampUs t, const StampedPose2& s) { return t < s.utime; });
  const StampedPose2& b = *after;
  const StampedPose2& a = *(after - 1);
  const double f = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);
  return Pose2{a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
               wrap_angle(a.pose.theta + f * angle_diff(b.pose.theta, a.pose.theta))};
}

bool TruthTrack::add(TimestampUs utime, const Pose2& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!samples_.empty() && utime <= samples_.back().utime) return false;
  samples_.push_back({utime, pose});
  return true;
}

std::optional<Pose2> TruthTrack::at(TimestampUs utime) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return interpolate(samples_, utime);
}

std::vector<StampedPose2> TruthTrack::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

size_t TruthTrack::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_.size();
}

}  // namespace botlab::sim::twin
