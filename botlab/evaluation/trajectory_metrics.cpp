#include "botlab/evaluation/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::evaluation {

ErrorStatistics error_statistics(const std::vector<double>& errors) {
  ErrorStatistics s;
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  const double n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  return s;
}

RelativePoseError relative_pose_error(const std::vector<PoseResidual>& compared, std::size_t step) {
  if (step == 0) throw std::invalid_argument("relative pose error: the step d must be at least 1 estimate");
  RelativePoseError r;
  r.step = step;
  r.poses = compared.size();
  if (compared.size() <= step) return r;
  r.pairs = compared.size() - step;
  std::vector<double> translation, rotation;
  translation.reserve(r.pairs);
  rotation.reserve(r.pairs);
  double span_us = 0.0;
  for (std::size_t i = 0; i + step < compared.size(); ++i) {
    const PoseResidual& a = compared[i];
    const PoseResidual& b = compared[i + step];
    const Pose2 truth_motion = a.truth.between(b.truth);
    const Pose2 estimate_motion = a.estimate.between(b.estimate);
    const Pose2 error = truth_motion.inverse().compose(estimate_motion);
    translation.push_back(std::hypot(error.x, error.y));
    rotation.push_back(std::abs(wrap_angle(error.theta)));
    span_us += static_cast<double>(b.utime - a.utime);
  }
  r.mean_span_s = span_us / static_cast<double>(r.pairs) * 1e-6;
  r.translation_m = error_statistics(translation);
  r.rotation_rad = error_statistics(rotation);
  return r;
}

AbsoluteTrajectoryError absolute_trajectory_error(const std::vector<PoseResidual>& compared) {
  AbsoluteTrajectoryError a;
  a.poses = compared.size();
  if (!a.enough_poses()) return a;
  std::vector<PositionPair> pairs;
  pairs.reserve(compared.size());
  for (const PoseResidual& c : compared) pairs.push_back({{c.truth.x, c.truth.y}, {c.estimate.x, c.estimate.y}});
  a.truth_to_estimate = best_fit_alignment(pairs).value_or(Pose2{});
  std::vector<double> errors;
  errors.reserve(compared.size());
  for (const PositionPair& p : pairs) {
    const Point2 truth = a.truth_to_estimate.transform(p.truth);
    errors.push_back(std::hypot(p.estimate.x - truth.x, p.estimate.y - truth.y));
  }
  a.position_m = error_statistics(errors);
  return a;
}

TrajectoryMetrics trajectory_metrics(const std::vector<PoseResidual>& compared,
                                     const std::vector<std::size_t>& rpe_steps) {
  TrajectoryMetrics m;
  for (const std::size_t d : rpe_steps) m.relative.push_back(relative_pose_error(compared, d));
  m.absolute = absolute_trajectory_error(compared);
  return m;
}

}  // namespace botlab::evaluation
