#include "botlab/evaluation/trajectory_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace botlab::evaluation {

std::optional<Pose2> pose_at(const std::vector<StampedPose2>& truth, TimestampUs t, TimestampUs max_gap_us) {
  if (truth.empty() || t < truth.front().utime || t > truth.back().utime) return std::nullopt;
  auto after =
      std::lower_bound(truth.begin(), truth.end(), t, [](const StampedPose2& p, TimestampUs v) { return p.utime < v; });
  if (after->utime == t) return after->pose;
  const auto before = after - 1;
  if (after->utime - before->utime > max_gap_us) return std::nullopt;
  const double f = static_cast<double>(t - before->utime) / static_cast<double>(after->utime - before->utime);
  return interpolate(before->pose, after->pose, f);
}

Pose2 at_rotation_centre(const Pose2& truth, Point2 tracked_point) {
  const double c = std::cos(truth.theta), s = std::sin(truth.theta);
  return {truth.x - (c * tracked_point.x - s * tracked_point.y), truth.y - (s * tracked_point.x + c * tracked_point.y),
          truth.theta};
}

std::optional<Pose2> best_fit_alignment(const std::vector<PositionPair>& pairs) {
  if (pairs.empty()) return std::nullopt;
  Point2 mt, me;
  for (const auto& [t, e] : pairs) {
    mt = {mt.x + t.x, mt.y + t.y};
    me = {me.x + e.x, me.y + e.y};
  }
  const double n = static_cast<double>(pairs.size());
  mt = {mt.x / n, mt.y / n};
  me = {me.x / n, me.y / n};
  double dot = 0.0, cross = 0.0;
  for (const auto& [t, e] : pairs) {
    const double tx = t.x - mt.x, ty = t.y - mt.y, ex = e.x - me.x, ey = e.y - me.y;
    dot += tx * ex + ty * ey;
    cross += tx * ey - ty * ex;
  }
  const double angle = std::atan2(cross, dot);
  const double c = std::cos(angle), s = std::sin(angle);
  return Pose2{me.x - (c * mt.x - s * mt.y), me.y - (s * mt.x + c * mt.y), angle};
}

std::optional<Pose2> truth_alignment(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                     const TrajectoryCompareOptions& options) {
  const TimestampUs max_gap_us = seconds_to_us(options.max_truth_gap_s);
  std::vector<PositionPair> pairs;
  for (const StampedPose2& est : estimate) {
    if (const std::optional<Pose2> t = pose_at(truth, est.utime, max_gap_us)) {
      const Pose2 robot = at_rotation_centre(*t, options.truth_tracked_point);
      if (options.alignment == TrajectoryAlignment::kNone) return Pose2{};
      if (options.alignment == TrajectoryAlignment::kFirstPose) return est.pose.compose(robot.inverse());
      pairs.push_back({{robot.x, robot.y}, {est.pose.x, est.pose.y}});
    }
  }
  return best_fit_alignment(pairs);
}

TrajectoryErrors compare_trajectories(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                      const TrajectoryCompareOptions& options) {
  TrajectoryErrors e;
  const TimestampUs max_gap_us = seconds_to_us(options.max_truth_gap_s);
  const Pose2 align = truth_alignment(estimate, truth, options).value_or(Pose2{});  // truth -> estimate frame
  double sum_x = 0.0, sum_y = 0.0, sum_h = 0.0;
  for (const StampedPose2& est : estimate) {
    std::optional<Pose2> t = pose_at(truth, est.utime, max_gap_us);
    if (!t) {
      ++e.skipped;
      continue;
    }
    const Pose2 tr = align.compose(at_rotation_centre(*t, options.truth_tracked_point)).wrapped();
    const double dx = est.pose.x - tr.x;
    const double dy = est.pose.y - tr.y;
    const double dh = angle_diff(est.pose.theta, tr.theta);
    sum_x += dx * dx;
    sum_y += dy * dy;
    sum_h += dh * dh;
    ++e.compared;
    e.max_distance_m = std::max(e.max_distance_m, std::hypot(dx, dy));
    e.final_estimate = est;
    e.final_truth = tr;
    e.final_distance_m = std::hypot(dx, dy);
    e.final_heading_rad = std::abs(dh);
    e.residuals.push_back({est.utime, est.pose, tr});
  }
  if (e.compared > 0) {
    const double n = static_cast<double>(e.compared);
    e.rms_x_m = std::sqrt(sum_x / n);
    e.rms_y_m = std::sqrt(sum_y / n);
    e.rms_distance_m = std::sqrt((sum_x + sum_y) / n);
    e.rms_heading_rad = std::sqrt(sum_h / n);
  }
  return e;
}

std::optional<Point2> estimate_tracked_point(const std::vector<StampedPose2>& truth,
                                             const std::vector<StampedPose2>& motion) {
  constexpr TimestampUs kHalfWindowUs = 150000;
  constexpr double kWindowS = 2.0 * 0.15;
  constexpr TimestampUs kMaxGapUs = 1000000;
  // Normal equations of sum |(p_i - mean_k p) - (R_i - mean_k R) d|^2 over the turns k.
  double a11 = 0.0, a12 = 0.0, a22 = 0.0, b1 = 0.0, b2 = 0.0;
  std::size_t used = 0;
  std::vector<Pose2> turn;
  auto close_turn = [&]() {
    if (turn.size() >= 10) {
      double mx = 0, my = 0, mc = 0, ms = 0;
      for (const Pose2& p : turn) {
        mx += p.x;
        my += p.y;
        mc += std::cos(p.theta);
        ms += std::sin(p.theta);
      }
      const double n = static_cast<double>(turn.size());
      mx /= n, my /= n, mc /= n, ms /= n;
      for (const Pose2& p : turn) {
        // (R - mean R) d = [dc -ds; ds dc] d with dc, ds the centred cos and sin.
        const double dc = std::cos(p.theta) - mc, ds = std::sin(p.theta) - ms;
        const double px = p.x - mx, py = p.y - my;
        a11 += dc * dc + ds * ds;
        a22 += ds * ds + dc * dc;
        a12 += -dc * ds + ds * dc;
        b1 += dc * px + ds * py;
        b2 += -ds * px + dc * py;
      }
      used += turn.size();
    }
    turn.clear();
  };
  for (const StampedPose2& t : truth) {
    const std::optional<Pose2> before = pose_at(motion, t.utime - kHalfWindowUs, kMaxGapUs);
    const std::optional<Pose2> after = pose_at(motion, t.utime + kHalfWindowUs, kMaxGapUs);
    const bool turning = before && after && distance(*before, *after) / kWindowS < 0.02 &&
                         std::abs(angle_diff(after->theta, before->theta)) / kWindowS > 0.3;
    if (turning) {
      turn.push_back(t.pose);
    } else {
      close_turn();
    }
  }
  close_turn();
  const double det = a11 * a22 - a12 * a12;
  if (used == 0 || !(det > 1e-9)) return std::nullopt;
  return Point2{(a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det};
}

double max_drift_m(const std::vector<StampedPose2>& poses) {
  double drift = 0.0;
  for (const StampedPose2& p : poses) drift = std::max(drift, distance(p.pose, poses.front().pose));
  return drift;
}

}  // namespace botlab::evaluation
