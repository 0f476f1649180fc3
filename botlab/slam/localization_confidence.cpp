#include "botlab/slam/localization_confidence.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace botlab::slam {

void LocalizationConfidenceOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("localization confidence: ") + what);
  };
  require(max_position_std_m > 0.0 && std::isfinite(max_position_std_m), "max_position_std_m must be positive");
  require(max_heading_std_rad > 0.0 && std::isfinite(max_heading_std_rad), "max_heading_std_rad must be positive");
  require(near_radius_m > 0.0 && std::isfinite(near_radius_m), "near_radius_m must be positive");
  require(near_heading_rad > 0.0 && near_heading_rad <= kPi, "near_heading_rad must be in (0, pi]");
  require(min_weight_near >= 0.0 && min_weight_near <= 1.0, "min_weight_near must be in [0, 1]");
  require(min_weight_near_to_keep >= 0.0 && min_weight_near_to_keep <= min_weight_near,
          "min_weight_near_to_keep must be in [0, min_weight_near]");
  require(lose_factor >= 1.0 && std::isfinite(lose_factor), "lose_factor must be >= 1");
  require(scans_to_confirm >= 1, "scans_to_confirm must be >= 1");
  require(scans_to_lose >= 1, "scans_to_lose must be >= 1");
  require(fit_distance_m > 0.0 && std::isfinite(fit_distance_m), "fit_distance_m must be positive");
  require(min_fit_fraction >= 0.0 && min_fit_fraction <= 1.0, "min_fit_fraction must be in [0, 1]");
  require(min_fit_fraction_to_keep >= 0.0 && min_fit_fraction_to_keep <= min_fit_fraction,
          "min_fit_fraction_to_keep must be in [0, min_fit_fraction]");
  require(min_mode_weight >= 0.0 && min_mode_weight <= 1.0, "min_mode_weight must be in [0, 1]");
  require(recheck_ambiguous_scans >= 1, "recheck_ambiguous_scans must be >= 1");
}

namespace {

struct Moments {
  double w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
  void add(double weight, const Pose2& p) {
    w += weight;
    x += weight * p.x;
    y += weight * p.y;
    s += weight * std::sin(p.theta);
    c += weight * std::cos(p.theta);
  }
  Pose2 mean() const { return {x / w, y / w, std::atan2(s, c)}; }
  double circular_std() const {
    const double resultant = std::hypot(s, c) / w;
    return resultant > 0.0 ? std::sqrt(-2.0 * std::log(std::min(resultant, 1.0)))
                           : std::numeric_limits<double>::infinity();
  }
};

}  // namespace

CloudSpread measure_cloud(const std::vector<Particle>& particles, const Pose2& center, double near_radius_m,
                          double near_heading_rad) {
  double total = 0.0;
  for (const Particle& p : particles) total += p.weight;
  const bool equal = !(total > 0.0) || !std::isfinite(total);
  auto weight = [&](const Particle& p) { return equal ? 1.0 : p.weight; };
  const double r2 = near_radius_m * near_radius_m;
  auto near = [&](const Particle& p) {
    const double dx = p.pose.x - center.x, dy = p.pose.y - center.y;
    return dx * dx + dy * dy <= r2 && std::abs(angle_diff(p.pose.theta, center.theta)) <= near_heading_rad;
  };
  Moments all, close;
  for (const Particle& p : particles) {
    all.add(weight(p), p.pose);
    if (near(p)) close.add(weight(p), p.pose);
  }
  CloudSpread out;
  out.particles = particles.size();
  out.mean = all.mean();
  out.heading_std_rad = all.circular_std();
  out.weight_near = close.w / all.w;
  const Pose2 near_mean = close.w > 0.0 ? close.mean() : Pose2{};
  double var = 0.0, near_var = 0.0;
  for (const Particle& p : particles) {
    const double dx = p.pose.x - out.mean.x, dy = p.pose.y - out.mean.y;
    var += weight(p) * (dx * dx + dy * dy);
    if (close.w > 0.0 && near(p)) {
      const double nx = p.pose.x - near_mean.x, ny = p.pose.y - near_mean.y;
      near_var += weight(p) * (nx * nx + ny * ny);
    }
  }
  out.position_std_m = std::sqrt(var / all.w);
  if (close.w > 0.0) {
    out.near_position_std_m = std::sqrt(near_var / close.w);
    out.near_heading_std_rad = close.circular_std();
  } else {
    out.near_position_std_m = out.near_heading_std_rad = std::numeric_limits<double>::infinity();
  }
  return out;
}

LocalizationConfidence::LocalizationConfidence(LocalizationConfidenceOptions options) : options_(options) {
  options_.check();
}

void LocalizationConfidence::reset() {
  status_ = ConfidenceStatus{};
  misfit_streak_ = 0;
  since_search_ = 0;
}

const ConfidenceStatus& LocalizationConfidence::update(const std::vector<Particle>& weighted, const Pose2& estimate,
                                                       double fit_fraction, const PlaceCount* count_places,
                                                       const PoseHypothesis* top_mode) {
  const LocalizationConfidenceOptions& o = options_;
  ConfidenceStatus& s = status_;
  s.became_confident = s.lost_confidence = s.mismatch = s.searched = false;
  ++s.scans;
  const double mode_weight = top_mode ? top_mode->weight : 1.0;
  s.mode_weight = mode_weight;
  s.spread = measure_cloud(weighted, estimate, o.near_radius_m, o.near_heading_rad);
  s.fit_fraction = fit_fraction;
  const CloudSpread& c = s.spread;
  const bool tight = c.near_position_std_m <= o.max_position_std_m && c.near_heading_std_rad <= o.max_heading_std_rad &&
                     c.weight_near >= o.min_weight_near && mode_weight >= o.min_mode_weight;
  s.passed = tight && fit_fraction >= o.min_fit_fraction;
  misfit_streak_ = tight && fit_fraction < o.min_fit_fraction_to_keep ? misfit_streak_ + 1 : 0;
  if (misfit_streak_ >= o.scans_to_lose) {
    s.mismatch = true;
    misfit_streak_ = 0;
  }
  if (!s.confident) {
    s.streak = s.passed ? s.streak + 1 : 0;
    ++since_search_;
    auto search = [&] {
      s.places = (*count_places)();
      s.searched = true;
      s.ambiguous = s.places > 1;
      since_search_ = 0;
    };
    if (s.streak >= o.scans_to_confirm) {
      if (count_places) search();
      if (s.ambiguous) {
        s.streak = 0;
      } else {
        s.confident = s.became_confident = true;
        s.streak = 0;
      }
    } else if (count_places && top_mode && since_search_ >= o.recheck_ambiguous_scans) {
      const bool settled = top_mode->position_std_m <= o.max_position_std_m &&
                           top_mode->heading_std_rad <= o.max_heading_std_rad &&
                           top_mode->fit_fraction >= o.min_fit_fraction;
      if (settled || s.ambiguous) search();
    }
  } else {
    const bool kept = c.near_position_std_m <= o.lose_factor * o.max_position_std_m &&
                      c.near_heading_std_rad <= o.lose_factor * o.max_heading_std_rad &&
                      c.weight_near >= o.min_weight_near_to_keep && fit_fraction >= o.min_fit_fraction_to_keep;
    s.streak = kept ? 0 : s.streak + 1;
    if (s.streak >= o.scans_to_lose) {
      s.confident = false;
      s.lost_confidence = true;
      s.streak = 0;
    }
  }
  return s;
}

}  // namespace botlab::slam
