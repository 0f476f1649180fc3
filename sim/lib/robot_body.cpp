#include "sim/lib/robot_body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void RobotOptions::check() const {
  const RobotOptions& o = *this;
  require(positive(o.left_wheel_radius_m), "robot options: left wheel radius must be > 0 [m]");
  require(positive(o.right_wheel_radius_m), "robot options: right wheel radius must be > 0 [m]");
  require(positive(o.track_width_m), "robot options: track width must be > 0 [m]");
  require(positive(o.footprint_radius_m), "robot options: footprint radius must be > 0 [m]");
}

Pose2 integrate_arc(const Pose2& pose, double v_mps, double w_radps, double dt_s) {
  const double dtheta = w_radps * dt_s;
  const double ds = v_mps * dt_s;
  Pose2 out = pose;
  if (std::abs(dtheta) < 1e-9) {
    // Straight (second order in dtheta, well below double precision for such small turns).
    const double mid = pose.theta + 0.5 * dtheta;
    out.x += ds * std::cos(mid);
    out.y += ds * std::sin(mid);
  } else {
    const double r = ds / dtheta;
    out.x += r * (std::sin(pose.theta + dtheta) - std::sin(pose.theta));
    out.y -= r * (std::cos(pose.theta + dtheta) - std::cos(pose.theta));
  }
  out.theta = wrap_angle(pose.theta + dtheta);
  return out;
}

RobotBody::RobotBody(const World& world, const RobotOptions& options, const Pose2& start)
    : options_((options.check(), options)), collider_(world, options.footprint_radius_m), pose_(start) {}

BodyStep RobotBody::step(double left_ground_mps, double right_ground_mps, double dt_s) {
  const double v = 0.5 * (left_ground_mps + right_ground_mps);
  const double w = (right_ground_mps - left_ground_mps) / options_.track_width_m;
  const Pose2 free_end = integrate_arc(pose_, v, w, dt_s);
  BodyStep out;
  out.move = collider_.move({pose_.x, pose_.y}, {free_end.x - pose_.x, free_end.y - pose_.y});
  const double dx = out.move.end.x - pose_.x;
  const double dy = out.move.end.y - pose_.y;
  const double mid_heading = pose_.theta + 0.5 * w * dt_s;
  out.forward_speed_mps = (dx * std::cos(mid_heading) + dy * std::sin(mid_heading)) / dt_s;
  out.yaw_rate_radps = w;
  pose_ = {out.move.end.x, out.move.end.y, free_end.theta};
  return out;
}

}  // namespace botlab::sim
