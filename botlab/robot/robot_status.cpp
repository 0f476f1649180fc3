#include "botlab/robot/robot_status.hpp"

#include <cstdio>

#include "botlab/common/statistics.hpp"

namespace botlab::robot {

namespace {
constexpr size_t kLidarKept = 64;  // scans waiting for their SLAM_POSE (6 s at 10 Hz)
}

void RobotStatus::on_message(const std::string& channel, double now_s) {
  if (period_start_s_ < 0) period_start_s_ = now_s;
  ++period_counts_[channel];
  ++totals_[channel];
}

void RobotStatus::on_lidar(int64_t utime, int rays, double now_s) {
  last_rays_ = rays;
  lidar_arrivals_.emplace_back(utime, now_s);
  if (lidar_arrivals_.size() > kLidarKept) lidar_arrivals_.pop_front();
}

void RobotStatus::on_slam_pose(int64_t utime, double now_s) {
  for (auto it = lidar_arrivals_.begin(); it != lidar_arrivals_.end(); ++it) {
    if (it->first != utime) continue;
    period_lags_s_.push_back(now_s - it->second);
    all_lags_s_.push_back(now_s - it->second);
    lidar_arrivals_.erase(lidar_arrivals_.begin(), it + 1);
    return;
  }
}

void RobotStatus::on_exploration_state(const std::string& state) { exploration_state_ = state; }

double RobotStatus::rate(const std::string& channel, double period_s) const {
  const auto it = period_counts_.find(channel);
  return it == period_counts_.end() || period_s <= 0 ? 0.0 : static_cast<double>(it->second) / period_s;
}

uint64_t RobotStatus::total(const std::string& channel) const {
  const auto it = totals_.find(channel);
  return it == totals_.end() ? 0 : it->second;
}

std::string RobotStatus::take_line(double now_s, double elapsed_s, const ProgramsUp& programs) {
  const double period_s = period_start_s_ < 0 ? 0.0 : now_s - period_start_s_;
  char lag[32] = "-";
  if (const auto m = median(period_lags_s_)) std::snprintf(lag, sizeof lag, "%.0f ms", 1000.0 * *m);
  char line[512];
  std::snprintf(line, sizeof line,
                "botlab robot %.1f s | odom %.0f Hz imu %.0f enc %.0f cmd %.0f | lidar %.1f Hz %d rays | "
                "slam %.1f Hz lag %s map %.1f Hz | explore: %s | %d/%d up, %d restarts",
                elapsed_s, rate("ODOMETRY", period_s), rate("MBOT_IMU", period_s), rate("MBOT_ENCODERS", period_s),
                rate("MBOT_MOTOR_COMMAND", period_s), rate("LIDAR", period_s), last_rays_, rate("SLAM_POSE", period_s),
                lag, rate("SLAM_MAP", period_s), exploration_state_.empty() ? "-" : exploration_state_.c_str(),
                programs.running, programs.configured, programs.restarts);
  period_counts_.clear();
  period_lags_s_.clear();
  period_start_s_ = now_s;
  return line;
}

}  // namespace botlab::robot
