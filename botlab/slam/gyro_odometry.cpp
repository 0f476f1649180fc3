#include "botlab/slam/gyro_odometry.hpp"

#include <cmath>
#include <stdexcept>

namespace botlab::slam {

void GyroOdometryOptions::check() const {
  for (double v :
       {switch_threshold_rad, standstill_speed_mps, standstill_turn_radps, max_gyro_wait_s, max_gyro_gap_s}) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument("gyro odometry: limits must be finite and >= 0");
  }
  if (!(bias_time_constant_s > 0.0) || !std::isfinite(bias_time_constant_s)) {
    throw std::invalid_argument("gyro odometry: bias_time_constant_s must be positive");
  }
}

GyroOdometry::GyroOdometry(GyroOdometryOptions options) : options_(options) { options_.check(); }

std::vector<StampedPose2> GyroOdometry::add_odometry(const StampedPose2& odometry) {
  const TimestampUs newest =
      !pending_.empty() ? pending_.back().utime : (last_odometry_ ? last_odometry_->utime : INT64_MIN);
  if (odometry.utime <= newest) {
    ++counters_.dropped;
    return {};
  }
  pending_.push_back(odometry);
  return release();
}

std::vector<StampedPose2> GyroOdometry::add_gyro(TimestampUs utime, double yaw_rate_radps) {
  if ((!gyro_.empty() && utime <= gyro_.back().utime) || !std::isfinite(yaw_rate_radps)) {
    ++counters_.dropped;
    return {};
  }
  gyro_.push_back({utime, yaw_rate_radps});
  ++counters_.gyro_samples;
  return release();
}

std::optional<double> GyroOdometry::gyro_turn_rad(TimestampUs from, TimestampUs to) const {
  if (gyro_.empty() || gyro_.front().utime > from || gyro_.back().utime < to) return std::nullopt;
  // Trapezoids over the samples, the rate interpolated linearly at from and to.
  auto rate_at = [&](TimestampUs t) {
    for (std::size_t i = 1; i < gyro_.size(); ++i) {
      if (gyro_[i].utime >= t) {
        const double f =
            static_cast<double>(t - gyro_[i - 1].utime) / static_cast<double>(gyro_[i].utime - gyro_[i - 1].utime);
        return gyro_[i - 1].rate_radps + f * (gyro_[i].rate_radps - gyro_[i - 1].rate_radps);
      }
    }
    return gyro_.back().rate_radps;
  };
  double turn = 0.0;
  TimestampUs t = from;
  double r = rate_at(from);
  for (const GyroSample& g : gyro_) {
    if (g.utime <= from) continue;
    if (g.utime >= to) break;
    turn += 0.5 * (r + g.rate_radps) * us_to_seconds(g.utime - t);
    t = g.utime;
    r = g.rate_radps;
  }
  turn += 0.5 * (r + rate_at(to)) * us_to_seconds(to - t);
  return turn - bias_radps_ * us_to_seconds(to - from);
}

bool GyroOdometry::gyro_gap(TimestampUs from, TimestampUs to) const {
  const TimestampUs max_gap_us = seconds_to_us(options_.max_gyro_gap_s);
  for (std::size_t i = 1; i < gyro_.size(); ++i) {
    if (gyro_[i].utime <= from) continue;  // the pair ends before the interval
    if (gyro_[i].utime - gyro_[i - 1].utime > max_gap_us) return true;
    if (gyro_[i].utime >= to) break;
  }
  return false;
}

std::vector<StampedPose2> GyroOdometry::finish() { return release(true); }

std::vector<StampedPose2> GyroOdometry::release(bool at_end) {
  std::vector<StampedPose2> out;
  while (!pending_.empty()) {
    const StampedPose2 odo = pending_.front();
    if (!last_odometry_) {  // the first pose starts the fused track
      last_odometry_ = last_fused_ = odo;
      out.push_back(odo);
      pending_.pop_front();
      continue;
    }
    const TimestampUs from = last_odometry_->utime;
    std::optional<double> gyro_turn = gyro_turn_rad(from, odo.utime);
    const bool overdue = at_end || counters_.gyro_samples == 0 ||
                         pending_.back().utime - odo.utime > seconds_to_us(options_.max_gyro_wait_s);
    if (!gyro_turn && !overdue) break;                          // wait for the gyro
    const Pose2 step = last_odometry_->pose.between(odo.pose);  // in the previous odometry frame
    const double dt_s = us_to_seconds(odo.utime - from);
    const bool still = std::hypot(step.x, step.y) < options_.standstill_speed_mps * dt_s &&
                       std::abs(step.theta) < options_.standstill_turn_radps * dt_s;
    double turn = step.theta;
    if (!gyro_turn) {
      ++counters_.intervals_no_gyro;
    } else if (gyro_gap(from, odo.utime)) {
      ++counters_.intervals_gyro_gap;
    } else if (still) {
      // The gyro's mean rate while still is its bias (before this interval's correction).
      const double rate = *gyro_turn / dt_s + bias_radps_;
      const double a = bias_estimate_ ? std::min(1.0, dt_s / options_.bias_time_constant_s) : 1.0;
      bias_estimate_ = bias_estimate_.value_or(rate) + a * (rate - bias_estimate_.value_or(rate));
      bias_radps_ = *bias_estimate_;
      ++counters_.intervals_odometry;
    } else if (std::abs(*gyro_turn - step.theta) > options_.switch_threshold_rad) {
      turn = *gyro_turn;
      ++counters_.intervals_gyro;
    } else {
      ++counters_.intervals_odometry;
    }
    const Pose2 fused = last_fused_->pose.compose({step.x, step.y, turn}).wrapped();
    last_fused_ = StampedPose2{odo.utime, fused};
    last_odometry_ = odo;
    out.push_back(*last_fused_);
    pending_.pop_front();
  }
  // Gyro samples before the last fused time are no longer needed (keep the one at or before it).
  while (gyro_.size() > 1 && last_odometry_ && gyro_[1].utime <= last_odometry_->utime) gyro_.pop_front();
  return out;
}

}  // namespace botlab::slam
