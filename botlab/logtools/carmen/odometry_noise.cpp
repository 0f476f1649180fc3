#include "botlab/logtools/carmen/odometry_noise.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::carmen {

namespace {
void check_field(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("odometry noise: ") + name + " must be a finite number >= 0, got " +
                                std::to_string(value));
  }
}
}  // namespace

void OdometryNoiseOptions::check() const {
  check_field(trans_std_per_m, "trans_std_per_m");
  check_field(rot_std_per_rad, "rot_std_per_rad");
  check_field(rot_std_per_m, "rot_std_per_m");
  check_field(trans_std_per_rad, "trans_std_per_rad");
  check_field(min_trans_for_heading_m, "min_trans_for_heading_m");
}

OdometryMotion decompose_motion(const Pose2& from, const Pose2& to, double min_trans_for_heading_m) {
  const Pose2 d = from.between(to);
  const double length = std::hypot(d.x, d.y);
  const double dtheta = angle_diff(to.theta, from.theta);
  OdometryMotion m;
  if (length < min_trans_for_heading_m) {
    m.trans_m = d.x;
    m.lateral_m = d.y;
    m.rot2_rad = dtheta;
    return m;
  }
  m.rot1_rad = std::atan2(d.y, d.x);
  m.trans_m = length;
  if (std::fabs(m.rot1_rad) > 0.5 * kPi) {
    m.rot1_rad -= m.rot1_rad > 0.0 ? kPi : -kPi;
    m.trans_m = -length;
  }
  m.rot2_rad = wrap_angle(dtheta - m.rot1_rad);
  return m;
}

Pose2 apply_motion(const Pose2& start, const OdometryMotion& motion) {
  const double phi = start.theta + motion.rot1_rad;
  const double c = std::cos(phi), s = std::sin(phi);
  return {start.x + c * motion.trans_m - s * motion.lateral_m, start.y + s * motion.trans_m + c * motion.lateral_m,
          wrap_angle(phi + motion.rot2_rad)};
}

OdometryMotionStd motion_noise_std(const OdometryMotion& m, const OdometryNoiseOptions& o) {
  const double t = std::hypot(m.trans_m, m.lateral_m);
  const double rot_from_trans = o.rot_std_per_m * t;
  OdometryMotionStd s;
  s.rot1_rad = std::hypot(o.rot_std_per_rad * m.rot1_rad, rot_from_trans);
  s.trans_m = std::hypot(o.trans_std_per_m * t, o.trans_std_per_rad * std::hypot(m.rot1_rad, m.rot2_rad));
  s.rot2_rad = std::hypot(o.rot_std_per_rad * m.rot2_rad, rot_from_trans);
  return s;
}

OdometryMotion perturb_motion(const OdometryMotion& m, const OdometryNoiseOptions& o, Rng& rng) {
  const OdometryMotionStd s = motion_noise_std(m, o);
  OdometryMotion out = m;
  out.rot1_rad = m.rot1_rad + rng.gaussian(s.rot1_rad);
  const double trans_noise = rng.gaussian(s.trans_m);
  const double t = std::hypot(m.trans_m, m.lateral_m);
  if (t > 0.0) {
    const double scale = (t + trans_noise) / t;
    out.trans_m = m.trans_m * scale;
    out.lateral_m = m.lateral_m * scale;
  } else {
    out.trans_m = trans_noise;
    out.lateral_m = 0.0;
  }
  out.rot2_rad = m.rot2_rad + rng.gaussian(s.rot2_rad);
  return out;
}

std::vector<Pose2> synthesize_odometry(const std::vector<Pose2>& reference, const OdometryNoiseOptions& options,
                                       uint64_t seed) {
  options.check();
  std::vector<Pose2> odometry;
  odometry.reserve(reference.size());
  if (reference.empty()) return odometry;
  Rng rng(seed);
  odometry.push_back(reference.front().wrapped());
  for (std::size_t k = 1; k < reference.size(); ++k) {
    const OdometryMotion motion = decompose_motion(reference[k - 1], reference[k], options.min_trans_for_heading_m);
    odometry.push_back(apply_motion(odometry.back(), perturb_motion(motion, options, rng)));
  }
  return odometry;
}

}  // namespace botlab::carmen
