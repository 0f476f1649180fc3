#include "botlab/control/map_frame.hpp"

#include <cmath>
#include <stdexcept>

namespace botlab {
namespace {
bool finite(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }
}  // namespace

MapFrameCorrection::MapFrameCorrection(double history_s) {
  if (!std::isfinite(history_s) || history_s <= 0.0) {
    throw std::invalid_argument("MapFrameCorrection: history_s must be > 0");
  }
  history_us_ = seconds_to_us(history_s);
}

bool MapFrameCorrection::add_odometry(const StampedPose2& odometry) {
  if (!finite(odometry.pose)) return false;
  if (!history_.empty() && odometry.utime < history_.back().utime) return false;
  history_.push_back(odometry);
  while (history_.size() > 2 && history_.front().utime < odometry.utime - history_us_) history_.pop_front();
  return true;
}

std::optional<Pose2> MapFrameCorrection::odometry_at(TimestampUs utime) const {
  if (history_.empty()) return std::nullopt;
  if (utime <= history_.front().utime) return history_.front().pose;
  if (utime >= history_.back().utime) return history_.back().pose;
  // Last sample at or before utime (the history is short: a linear scan from the back).
  std::size_t i = history_.size() - 1;
  while (i > 0 && history_[i].utime > utime) --i;
  const StampedPose2& a = history_[i];
  const StampedPose2& b = history_[i + 1];
  if (b.utime == a.utime) return b.pose;
  const double f = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);
  return interpolate(a.pose, b.pose, f);
}

bool MapFrameCorrection::add_map_pose(const StampedPose2& map_pose) {
  if (!finite(map_pose.pose)) return false;
  const std::optional<Pose2> odom = odometry_at(map_pose.utime);
  if (!odom) return false;
  correction_ = map_pose.pose.compose(odom->inverse());
  return true;
}

std::optional<Pose2> MapFrameCorrection::to_map(const Pose2& odometry) const {
  if (!correction_) return std::nullopt;
  return correction_->compose(odometry).wrapped();
}

}  // namespace botlab
