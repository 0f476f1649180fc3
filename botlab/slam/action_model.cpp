#include "botlab/slam/action_model.hpp"

#include <cmath>
#include <stdexcept>

namespace botlab::slam {

void ActionModelOptions::check() const {
  for (double v :
       {rot_var_per_rot2, rot_var_per_trans2, trans_var_per_trans2, trans_var_per_rot2, min_trans_for_heading_m}) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("action model: noise coefficients must be finite and >= 0");
    }
  }
}

OdometryMotion decompose_motion(const Pose2& from, const Pose2& to, double min_trans_for_heading_m) {
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double heading_change = angle_diff(to.theta, from.theta);
  double trans = std::hypot(dx, dy);
  if (trans < min_trans_for_heading_m) return {0.0, trans, heading_change};
  double rot1 = angle_diff(std::atan2(dy, dx), from.theta);
  if (std::abs(rot1) > kPi / 2) {  // backwards: turn the other way and drive in reverse
    rot1 = wrap_angle(rot1 + kPi);
    trans = -trans;
  }
  return {rot1, trans, wrap_angle(heading_change - rot1)};
}

Pose2 apply_motion(const Pose2& start, const OdometryMotion& motion) {
  const double heading = start.theta + motion.rot1_rad;
  return {start.x + motion.trans_m * std::cos(heading), start.y + motion.trans_m * std::sin(heading),
          wrap_angle(heading + motion.rot2_rad)};
}

OdometryActionModel::OdometryActionModel(ActionModelOptions options) : options_(options) { options_.check(); }

OdometryActionModel::NoiseStd OdometryActionModel::noise_std(const OdometryMotion& m) const {
  const ActionModelOptions& o = options_;
  const double rot1_sq = m.rot1_rad * m.rot1_rad;
  const double rot2_sq = m.rot2_rad * m.rot2_rad;
  const double trans_sq = m.trans_m * m.trans_m;
  return {std::sqrt(o.rot_var_per_rot2 * rot1_sq + o.rot_var_per_trans2 * trans_sq),
          std::sqrt(o.trans_var_per_trans2 * trans_sq + o.trans_var_per_rot2 * (rot1_sq + rot2_sq)),
          std::sqrt(o.rot_var_per_rot2 * rot2_sq + o.rot_var_per_trans2 * trans_sq)};
}

Pose2 OdometryActionModel::sample(const Pose2& start, const OdometryMotion& motion, Rng& rng) const {
  const NoiseStd s = noise_std(motion);
  const OdometryMotion noisy{motion.rot1_rad + rng.gaussian(s.rot1_rad), motion.trans_m + rng.gaussian(s.trans_m),
                             motion.rot2_rad + rng.gaussian(s.rot2_rad)};
  return apply_motion(start, noisy);
}

}  // namespace botlab::slam
