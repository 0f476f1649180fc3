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
}

CloudSpread measure_cloud(const std::vector<Particle>& particles, const Pose2& center, double near_radius_m,
                          double near_heading_rad) {
  double total = 0.0;
  for (const Particle& p : particles) total += p.weight;
  const bool equal = !(total > 0.0) || !std::isfinite(total);
  auto weight = [&](const Particle& p) { return equal ? 1.0 : p.weight; };
  if (equal) total = static_cast<double>(particles.size());

  double x = 0.0, y = 0.0, s = 0.0, c = 0.0, near = 0.0;
  const double r2 = near_radius_m * near_radius_m;
  for (const Particle& p : particles) {
    const double w = weight(p);
    x += w * p.pose.x;
    y += w * p.pose.y;
    s += w * std::sin(p.pose.theta);
    c += w * std::cos(p.pose.theta);
    const double dx = p.pose.x - center.x, dy = p.pose.y - center.y;
    if (dx * dx + dy * dy <= r2 && std::abs(angle_diff(p.pose.theta, center.theta)) <= near_heading_rad) near += w;
  }
  CloudSpread out;
  out.particles = particles.size();
  out.mean = {x / total, y / total, std::atan2(s, c)};
  double var = 0.0;
  for (const Particle& p : particles) {
    const double dx = p.pose.x - out.mean.x, dy = p.pose.y - out.mean.y;
    var += weight(p) * (dx * dx + dy * dy);
  }
  out.position_std_m = std::sqrt(var / total);
  const double resultant = std::hypot(s, c) / total;
  out.heading_std_rad = resultant > 0.0 ? std::sqrt(-2.0 * std::log(std::min(resultant, 1.0)))
                                        : std::numeric_limits<double>::infinity();
  out.weight_near = near / total;
  return out;
}

LocalizationConfidence::LocalizationConfidence(LocalizationConfidenceOptions options) : options_(options) {
  options_.check();
}

void LocalizationConfidence::reset() { status_ = ConfidenceStatus{}; }

const ConfidenceStatus& LocalizationConfidence::update(const std::vector<Particle>& weighted, const Pose2& estimate) {
  const LocalizationConfidenceOptions& o = options_;
  ConfidenceStatus& s = status_;
  s.became_confident = s.lost_confidence = false;
  ++s.scans;
  s.spread = measure_cloud(weighted, estimate, o.near_radius_m, o.near_heading_rad);
  const CloudSpread& c = s.spread;
  s.passed = c.position_std_m <= o.max_position_std_m && c.heading_std_rad <= o.max_heading_std_rad &&
             c.weight_near >= o.min_weight_near;
  if (!s.confident) {
    s.streak = s.passed ? s.streak + 1 : 0;
    if (s.streak >= o.scans_to_confirm) {
      s.confident = s.became_confident = true;
      s.streak = 0;
    }
  } else {
    const bool kept = c.position_std_m <= o.lose_factor * o.max_position_std_m &&
                      c.heading_std_rad <= o.lose_factor * o.max_heading_std_rad &&
                      c.weight_near >= o.min_weight_near_to_keep;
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
