#include "botlab/control/rtr_controller.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace botlab {
namespace {
constexpr double kHalfTurn = 3.14159265358979323846;
}  // namespace

void RtrOptions::check() const {
  const std::pair<const char*, double> positive[] = {{"kw", kw},
                                                     {"kd", kd},
                                                     {"distance_threshold_m", distance_threshold_m},
                                                     {"angle_threshold_rad", angle_threshold_rad},
                                                     {"reorient_threshold_rad", reorient_threshold_rad},
                                                     {"shaping_decel_mps2", shaping_decel_mps2}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("RtrOptions: ") + name + " must be positive and finite");
    }
  }
  if (reorient_threshold_rad <= angle_threshold_rad) {
    throw std::invalid_argument("RtrOptions: reorient_threshold_rad must exceed angle_threshold_rad");
  }
  limits.check();
}

const char* to_string(RtrPhase phase) {
  switch (phase) {
    case RtrPhase::kIdle: return "idle";
    case RtrPhase::kTurning: return "turning";
    case RtrPhase::kDriving: return "driving";
    case RtrPhase::kFinalTurn: return "final_turn";
    case RtrPhase::kDone: return "done";
  }
  return "?";
}

RtrController::RtrController(RtrOptions options) : options_(options), limiter_(options.limits) { options_.check(); }

bool RtrController::set_path(const std::vector<Pose2>& waypoints, const Pose2& pose) {
  for (const auto& w : waypoints) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.theta)) return false;
  }
  path_ = waypoints;
  target_ = 0;
  phase_ = path_.empty() ? RtrPhase::kIdle : RtrPhase::kTurning;
  if (!path_.empty()) advance(pose);
  // Speed shaping: a new path whose first waypoint lies nearly ahead is driven at once.
  if (options_.shape_speed && phase_ == RtrPhase::kTurning) {
    const Pose2& goal = path_[target_];
    const double alpha = angle_diff(std::atan2(goal.y - pose.y, goal.x - pose.x), pose.theta);
    if (std::abs(alpha) < options_.reorient_threshold_rad) phase_ = RtrPhase::kDriving;
  }
  return true;
}

// Skips waypoints already reached; after the last one, turns to its heading or finishes.
void RtrController::advance(const Pose2& pose) {
  while (target_ < path_.size() && distance(pose, path_[target_]) < options_.distance_threshold_m) {
    ++target_;
  }
  if (target_ < path_.size()) {
    phase_ = RtrPhase::kTurning;
  } else {
    target_ = path_.size() - 1;
    phase_ = options_.align_final_heading ? RtrPhase::kFinalTurn : RtrPhase::kDone;
  }
}

// The turn [rad, 0..pi] the path makes at waypoint i: between the segment arriving at it and the
// one leaving it; pi at the last waypoint (the robot stops there).
double RtrController::turn_angle_at(std::size_t i) const {
  if (i + 1 >= path_.size()) return kHalfTurn;
  if (i == 0) return 0.0;
  const Pose2& a = path_[i - 1];
  const Pose2& b = path_[i];
  const Pose2& c = path_[i + 1];
  const double in = std::atan2(b.y - a.y, b.x - a.x);
  const double out = std::atan2(c.y - b.y, c.x - b.x);
  return std::abs(angle_diff(out, in));
}

double RtrController::shaped_speed(const Pose2&, double alpha, double d) const {
  const double max_v = options_.limits.max_v_mps;
  const double reorient = options_.reorient_threshold_rad;
  double v = std::min(max_v, speed_limit_mps_);
  v = std::min(v, max_v * std::max(0.0, 1.0 - std::abs(alpha) / reorient));
  const double v_turn = max_v * std::max(0.0, 1.0 - turn_angle_at(target_) / reorient);
  v = std::min(v, std::sqrt(v_turn * v_turn + 2.0 * options_.shaping_decel_mps2 * d));
  if (target_ + 1 >= path_.size()) v = std::min(v, options_.kd * d);
  return std::max(0.0, v);
}

VelocityCommand RtrController::update(const Pose2& pose, double dt_s) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    return limiter_.last();
  }
  VelocityCommand desired;
  if (phase_ == RtrPhase::kTurning || phase_ == RtrPhase::kDriving) {
    const Pose2& goal = path_[target_];
    const double d = distance(pose, goal);
    if (d < options_.distance_threshold_m) {
      const bool driving = phase_ == RtrPhase::kDriving;
      ++target_;
      advance(pose);
      // Through the waypoint without stopping when the next one lies nearly ahead.
      if (options_.shape_speed && driving && phase_ == RtrPhase::kTurning) {
        const Pose2& next = path_[target_];
        const double next_alpha = angle_diff(std::atan2(next.y - pose.y, next.x - pose.x), pose.theta);
        if (std::abs(next_alpha) < options_.reorient_threshold_rad) phase_ = RtrPhase::kDriving;
      }
    } else {
      const double alpha = angle_diff(std::atan2(goal.y - pose.y, goal.x - pose.x), pose.theta);
      if (phase_ == RtrPhase::kTurning && std::abs(alpha) < options_.angle_threshold_rad) {
        phase_ = RtrPhase::kDriving;
      } else if (phase_ == RtrPhase::kDriving && std::abs(alpha) > options_.reorient_threshold_rad) {
        phase_ = RtrPhase::kTurning;
      }
      desired.w_radps = options_.kw * alpha;
      if (phase_ != RtrPhase::kDriving) {
        desired.v_mps = 0.0;
      } else {
        desired.v_mps = options_.shape_speed ? shaped_speed(pose, alpha, d) : options_.kd * d;
      }
    }
  }
  if (phase_ == RtrPhase::kFinalTurn) {
    const double alpha = angle_diff(path_.back().theta, pose.theta);
    if (std::abs(alpha) < options_.angle_threshold_rad) {
      phase_ = RtrPhase::kDone;
    } else {
      desired.w_radps = options_.kw * alpha;
    }
  }
  if (phase_ == RtrPhase::kIdle || phase_ == RtrPhase::kDone) {
    // Stop outright: the wheel controllers ramp the wheels down themselves.
    limiter_.reset();
    return {};
  }
  return limiter_.apply(desired, dt_s);
}

}  // namespace botlab
