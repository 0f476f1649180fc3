#include "botlab/slam/look_alikes.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace botlab::slam {

void LookAlikeOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("look-alikes: ") + what);
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  require(max_keyframes >= 1, "max_keyframes must be >= 1");
  require(keyframe_spacing_m >= 0.0 && std::isfinite(keyframe_spacing_m), "keyframe_spacing_m must be >= 0");
  require(keyframe_spacing_rad >= 0.0 && std::isfinite(keyframe_spacing_rad), "keyframe_spacing_rad must be >= 0");
  require(endpoints_per_keyframe >= 1, "endpoints_per_keyframe must be >= 1");
  require(positive(coarse_xy_step_m), "coarse_xy_step_m must be positive");
  require(coarse_theta_step_rad > 0.0 && coarse_theta_step_rad <= kPi, "coarse_theta_step_rad must be in (0, pi]");
  require(coarse_endpoints >= 1, "coarse_endpoints must be >= 1");
  require(positive(coarse_max_range_m), "coarse_max_range_m must be positive");
  require(positive(coarse_fit_distance_m), "coarse_fit_distance_m must be positive");
  require(coarse_min_ratio > 0.0 && coarse_min_ratio <= 1.0, "coarse_min_ratio must be in (0, 1]");
  require(max_candidates >= 0, "max_candidates must be >= 0");
  require(positive(suppression_xy_m), "suppression_xy_m must be positive");
  require(positive(suppression_theta_rad), "suppression_theta_rad must be positive");
  require(positive(distinct_score_margin), "distinct_score_margin must be positive");
  require(distinct_evidence_nats >= 0.0 && std::isfinite(distinct_evidence_nats),
          "distinct_evidence_nats must be >= 0");
  require(distinct_min_mean_deficit >= 0.0 && std::isfinite(distinct_min_mean_deficit),
          "distinct_min_mean_deficit must be >= 0");
  require(believed_xy_m >= 0.0 && std::isfinite(believed_xy_m), "believed_xy_m must be >= 0");
  require(believed_theta_rad >= 0.0 && std::isfinite(believed_theta_rad), "believed_theta_rad must be >= 0");
  require(positive(distinct_fit_m), "distinct_fit_m must be positive");
  require(distinct_miss_m >= distinct_fit_m && std::isfinite(distinct_miss_m),
          "distinct_miss_m must be >= distinct_fit_m");
  require(distinct_min_fraction >= 0.0 && distinct_min_fraction <= 1.0, "distinct_min_fraction must be in [0, 1]");
  require(distinct_min_endpoints >= 1, "distinct_min_endpoints must be >= 1");
  require(distinct_ratio >= 1.0 && std::isfinite(distinct_ratio), "distinct_ratio must be >= 1");
}

LookAlikeSearch::LookAlikeSearch(const OccupancyGrid& map, const LikelihoodField& field, const FreeSpace& space,
                                 LookAlikeOptions options)
    : options_(options),
      width_(map.width()),
      height_(map.height()),
      meters_per_cell_(map.meters_per_cell()),
      origin_(map.origin()) {
  options_.check();
  const int step = std::max(1, static_cast<int>(std::lround(options_.coarse_xy_step_m / meters_per_cell_)));
  free_mask_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
  for (const CellIndex& c : space.cells()) {
    if (c.x % step == 0 && c.y % step == 0) lattice_.push_back(map.cell_center(c));
    if (c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_) {
      free_mask_[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x)] = 1;
    }
  }
  fit_mask_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      fit_mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)] =
          field.distance_at(map.cell_center({x, y})) <= options_.coarse_fit_distance_m;
    }
  }
}

void LookAlikeSearch::add_scan(const Pose2& odometry_pose, const std::vector<Point2>& endpoints_robot) {
  Keyframe k;
  k.odometry = odometry_pose;
  const std::size_t n = endpoints_robot.size();
  const auto keep = static_cast<std::size_t>(options_.endpoints_per_keyframe);
  if (n <= keep) {
    k.endpoints = endpoints_robot;
  } else {
    for (std::size_t i = 0; i < keep; ++i) k.endpoints.push_back(endpoints_robot[i * n / keep]);
  }
  // The newest replaces the last keyframe while it is still near the one before it.
  if (keyframes_.size() >= 2) {
    const Pose2& before = keyframes_[keyframes_.size() - 2].odometry;
    if (distance(before, odometry_pose) < options_.keyframe_spacing_m &&
        std::abs(angle_diff(odometry_pose.theta, before.theta)) < options_.keyframe_spacing_rad) {
      keyframes_.back() = std::move(k);
      return;
    }
  }
  keyframes_.push_back(std::move(k));
  while (keyframes_.size() > static_cast<std::size_t>(options_.max_keyframes)) keyframes_.pop_front();
}

std::vector<Point2> LookAlikeSearch::recent_endpoints() const {
  std::vector<Point2> points;
  if (keyframes_.empty()) return points;
  const Pose2 to_newest = keyframes_.back().odometry.inverse();
  for (const Keyframe& k : keyframes_) {
    const Pose2 frame = to_newest.compose(k.odometry);
    for (const Point2& e : k.endpoints) points.push_back(frame.transform(e));
  }
  return points;
}

double LookAlikeSearch::fine_score(const LikelihoodField& field, const std::vector<Point2>& points,
                                   const Pose2& pose) const {
  if (points.empty()) return field.far_log_likelihood();
  double sum = 0.0;
  for (const Point2& p : points) sum += field.log_likelihood_at(pose.transform(p));
  return sum / static_cast<double>(points.size());
}

double LookAlikeSearch::score(const LikelihoodField& field, const Pose2& pose) const {
  return fine_score(field, recent_endpoints(), pose);
}

LookAlikePlace LookAlikeSearch::climb(const LikelihoodField& field, const std::vector<Point2>& points,
                                      const Pose2& start) const {
  LookAlikePlace best{start, fine_score(field, points, start)};
  for (double step : {0.04, 0.02, 0.01}) {
    for (int iteration = 0; iteration < 20; ++iteration) {
      LookAlikePlace next = best;
      const Pose2 moves[6] = {{step, 0, 0}, {-step, 0, 0}, {0, step, 0}, {0, -step, 0}, {0, 0, step}, {0, 0, -step}};
      for (const Pose2& m : moves) {
        const Pose2 p{best.pose.x + m.x, best.pose.y + m.y, wrap_angle(best.pose.theta + m.theta)};
        const double s = fine_score(field, points, p);
        if (s > next.score) next = {p, s};
      }
      if (!(next.score > best.score)) break;
      best = next;
    }
  }
  return best;
}

std::size_t LookAlikeSearch::coarse_hits(const std::vector<Point2>& points, const Pose2& pose) const {
  std::size_t hits = 0;
  for (const Point2& p : points) {
    const Point2 w = pose.transform(p);
    const CellIndex c = GridFrame{origin_, meters_per_cell_}.world_to_cell(w);
    if (c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_) {
      hits +=
          fit_mask_[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x)];
    }
  }
  return hits;
}

namespace {

bool near(const Pose2& a, const Pose2& b, double xy_m, double theta_rad) {
  return std::hypot(a.x - b.x, a.y - b.y) <= xy_m && std::abs(angle_diff(a.theta, b.theta)) <= theta_rad;
}

// The first max_candidates of `candidates` (best first) that are not near the winner (as given
// or climbed) or near one chosen before.
std::vector<Pose2> suppress_near_candidates(const std::vector<Pose2>& candidates, const Pose2& winner,
                                            const Pose2& climbed_winner, const LookAlikeOptions& o) {
  std::vector<Pose2> chosen;
  for (const Pose2& c : candidates) {
    if (chosen.size() >= static_cast<std::size_t>(o.max_candidates)) break;
    if (near(c, winner, o.suppression_xy_m, o.suppression_theta_rad) ||
        near(c, climbed_winner, o.suppression_xy_m, o.suppression_theta_rad)) {
      continue;
    }
    bool suppressed = false;
    for (const Pose2& k : chosen) suppressed = suppressed || near(c, k, o.suppression_xy_m, o.suppression_theta_rad);
    if (!suppressed) chosen.push_back(c);
  }
  return chosen;
}

// The places of `refined` in order of score, each one not near a better one.
std::vector<LookAlikePlace> distinct_rivals(std::vector<LookAlikePlace> refined, const LookAlikeOptions& o) {
  std::stable_sort(refined.begin(), refined.end(),
                   [](const LookAlikePlace& a, const LookAlikePlace& b) { return a.score > b.score; });
  std::vector<LookAlikePlace> rivals;
  for (const LookAlikePlace& p : refined) {
    bool same = false;
    for (const LookAlikePlace& k : rivals)
      same = same || near(p.pose, k.pose, o.suppression_xy_m, o.suppression_theta_rad);
    if (!same) rivals.push_back(p);
  }
  return rivals;
}

}  // namespace

LookAlikeResult LookAlikeSearch::check(const LikelihoodField& field, const Pose2& winner,
                                       const std::vector<Pose2>& believed) const {
  const LookAlikeOptions& o = options_;
  LookAlikeResult result;
  const std::vector<Point2> points = recent_endpoints();
  result.endpoints = points.size();
  result.winner = climb(field, points, winner);
  const std::vector<Point2> coarse = coarse_endpoints(points);
  if (coarse.empty() || o.max_candidates == 0) return result;
  const std::size_t winner_hits = std::max(coarse_hits(coarse, result.winner.pose), coarse_hits(coarse, winner));
  const auto needed = static_cast<std::size_t>(std::ceil(o.coarse_min_ratio * static_cast<double>(winner_hits)));
  const std::size_t allowed_misses = coarse.size() - std::min(needed, coarse.size());
  const std::vector<Pose2> chosen = suppress_near_candidates(
      coarse_candidates(coarse, allowed_misses, result.coarse_poses), winner, result.winner.pose, o);
  result.candidates = chosen.size();

  std::vector<double> winner_d(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    winner_d[i] = field.interpolated_distance_m(result.winner.pose.transform(points[i]));
  }
  std::vector<LookAlikePlace> refined;
  for (const Pose2& c : chosen) {
    if (auto p = refine_candidate(field, points, winner_d, result.winner, c, believed)) refined.push_back(*p);
  }
  result.rivals = distinct_rivals(std::move(refined), o);
  return result;
}

std::vector<Point2> LookAlikeSearch::coarse_endpoints(const std::vector<Point2>& points) const {
  std::vector<Point2> near_points;
  for (const Point2& p : points) {
    if (std::hypot(p.x, p.y) <= options_.coarse_max_range_m) near_points.push_back(p);
  }
  std::vector<Point2> coarse;
  const std::size_t n = near_points.size(), keep = static_cast<std::size_t>(options_.coarse_endpoints);
  for (std::size_t i = 0; i < std::min(n, keep); ++i) coarse.push_back(near_points[n <= keep ? i : i * n / keep]);
  return coarse;
}

std::vector<Pose2> LookAlikeSearch::coarse_candidates(const std::vector<Point2>& coarse, std::size_t allowed_misses,
                                                      std::size_t& coarse_poses) const {
  struct Candidate {
    std::size_t hits;
    Pose2 pose;
  };
  std::vector<Candidate> candidates;
  const int headings = std::max(1, static_cast<int>(std::lround(2.0 * kPi / options_.coarse_theta_step_rad)));
  std::vector<Point2> rotated(coarse.size());
  const double inv_cell = 1.0 / meters_per_cell_;
  for (int h = 0; h < headings; ++h) {
    const double theta = wrap_angle(-kPi + 2.0 * kPi * h / headings);
    const double c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i < coarse.size(); ++i) {
      rotated[i] = {c * coarse[i].x - s * coarse[i].y, s * coarse[i].x + c * coarse[i].y};
    }
    for (const Point2& at : lattice_) {
      ++coarse_poses;
      std::size_t misses = 0, hits = 0;
      for (const Point2& r : rotated) {
        const auto cx = static_cast<int>(std::floor((at.x + r.x - origin_.x) * inv_cell));
        const auto cy = static_cast<int>(std::floor((at.y + r.y - origin_.y) * inv_cell));
        const bool hit =
            cx >= 0 && cy >= 0 && cx < width_ && cy < height_ &&
            fit_mask_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx)];
        hits += hit;
        if (!hit && ++misses > allowed_misses) break;
      }
      if (misses <= allowed_misses) candidates.push_back({hits, {at.x, at.y, theta}});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.hits > b.hits; });
  std::vector<Pose2> poses;
  poses.reserve(candidates.size());
  for (const Candidate& c : candidates) poses.push_back(c.pose);
  return poses;
}

std::optional<LookAlikePlace> LookAlikeSearch::refine_candidate(const LikelihoodField& field,
                                                                const std::vector<Point2>& points,
                                                                const std::vector<double>& winner_d,
                                                                const LookAlikePlace& winner, const Pose2& candidate,
                                                                const std::vector<Pose2>& believed) const {
  const LookAlikeOptions& o = options_;
  LookAlikePlace p = climb(field, points, candidate);
  if (near(p.pose, winner.pose, o.suppression_xy_m, o.suppression_theta_rad)) return std::nullopt;
  if (!in_free_space(p.pose)) return std::nullopt;  // climbed into a wall or the unknown: the robot cannot be there
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = field.interpolated_distance_m(p.pose.transform(points[i]));
    p.winner_only += winner_d[i] <= o.distinct_fit_m && d >= o.distinct_miss_m;
    p.place_only += d <= o.distinct_fit_m && winner_d[i] >= o.distinct_miss_m;
  }
  const double mean_deficit = winner.score - p.score;
  p.evidence_deficit = field.options().log_likelihood_scale * mean_deficit * static_cast<double>(points.size());
  for (const Pose2& b : believed) p.believed = p.believed || near(p.pose, b, o.believed_xy_m, o.believed_theta_rad);
  const double needed_distinct = std::max(static_cast<double>(o.distinct_min_endpoints),
                                          o.distinct_min_fraction * static_cast<double>(points.size()));
  const bool by_evidence = o.distinct_evidence_nats > 0.0 && !p.believed &&
                           p.evidence_deficit >= o.distinct_evidence_nats &&
                           mean_deficit >= o.distinct_min_mean_deficit;
  const bool told_apart = p.score <= winner.score - o.distinct_score_margin || by_evidence ||
                          (static_cast<double>(p.winner_only) >= needed_distinct &&
                           static_cast<double>(p.winner_only) >= o.distinct_ratio * static_cast<double>(p.place_only));
  if (told_apart) return std::nullopt;
  return p;
}

bool LookAlikeSearch::in_free_space(const Pose2& pose) const {
  const int x = static_cast<int>(std::floor((pose.x - origin_.x) / meters_per_cell_));
  const int y = static_cast<int>(std::floor((pose.y - origin_.y) / meters_per_cell_));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
  return free_mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)] != 0;
}

}  // namespace botlab::slam
