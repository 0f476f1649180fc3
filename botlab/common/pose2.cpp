#include "botlab/common/pose2.hpp"

namespace botlab {

double wrap_angle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

double angle_diff(double to_rad, double from_rad) { return wrap_angle(to_rad - from_rad); }

Pose2 Pose2::compose(const Pose2& other) const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {x + c * other.x - s * other.y, y + s * other.x + c * other.y, wrap_angle(theta + other.theta)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, wrap_angle(-theta)};
}

Pose2 Pose2::between(const Pose2& to) const { return inverse().compose(to); }

Point2 Pose2::transform(const Point2& local) const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {x + c * local.x - s * local.y, y + s * local.x + c * local.y};
}

Pose2 interpolate(const Pose2& a, const Pose2& b, double fraction) {
  return {a.x + fraction * (b.x - a.x), a.y + fraction * (b.y - a.y),
          wrap_angle(a.theta + fraction * angle_diff(b.theta, a.theta))};
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace botlab
