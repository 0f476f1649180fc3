#include "botlab/slam/hypothesis_tracker.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::slam {

void HypothesisTrackerOptions::check() const {
  modes.check();
  look_alikes.check();
  if (reported < 1) throw std::invalid_argument("hypotheses: reported must be >= 1");
  if (!(rival_xy_std_m >= 0.0) || !std::isfinite(rival_xy_std_m) || !(rival_theta_std_rad >= 0.0) ||
      !std::isfinite(rival_theta_std_rad)) {
    throw std::invalid_argument("hypotheses: rival_xy_std_m and rival_theta_std_rad must be >= 0");
  }
  if (!(min_rival_weight >= 0.0 && min_rival_weight <= 1.0)) {
    throw std::invalid_argument("hypotheses: min_rival_weight must be in [0, 1]");
  }
}

HypothesisTracker::HypothesisTracker(const OccupancyGrid& map, const LikelihoodField& field, const FreeSpace& space,
                                     HypothesisTrackerOptions options, uint64_t seed)
    : options_((options.check(), options)),
      search_(map, field, space, options_.look_alikes),
      rng_(seed, "hypotheses") {}

void HypothesisTracker::add_scan(const Pose2& odometry_pose, const std::vector<Point2>& endpoints_robot) {
  search_.add_scan(odometry_pose, endpoints_robot);
  odometry_ = odometry_pose;
}

std::vector<Pose2> HypothesisTracker::believed() const {
  std::vector<Pose2> poses;
  for (const Believed& b : believed_) poses.push_back(b.place.compose(b.odometry.between(odometry_)));
  return poses;
}

const std::vector<PoseHypothesis>& HypothesisTracker::update(const std::vector<Particle>& weighted,
                                                             const LikelihoodField& field,
                                                             const std::vector<Point2>& endpoints_robot,
                                                             double fit_distance_m) {
  hypotheses_ = cluster_particles(weighted, options_.modes);
  if (hypotheses_.size() > static_cast<std::size_t>(options_.reported)) {
    hypotheses_.resize(static_cast<std::size_t>(options_.reported));
  }
  for (PoseHypothesis& h : hypotheses_) {
    std::size_t fitting = 0;
    for (const Point2& p : endpoints_robot)
      fitting += field.interpolated_distance_m(h.pose.transform(p)) <= fit_distance_m;
    h.fit_fraction =
        endpoints_robot.empty() ? -1.0 : static_cast<double>(fitting) / static_cast<double>(endpoints_robot.size());
  }
  return hypotheses_;
}

int HypothesisTracker::count_places(const LikelihoodField& field) {
  if (!options_.search_look_alikes || hypotheses_.empty() || search_.keyframes() == 0) return 1;
  last_search_ = search_.check(field, hypotheses_.front().pose, believed());
  ++searches_;
  believed_.push_back({last_search_->winner.pose, odometry_});
  if (believed_.size() > kMaxBelieved) believed_.erase(believed_.begin());
  return last_search_->places();
}

std::vector<Pose2> HypothesisTracker::with_rivals(const std::vector<Particle>& weighted) {
  if (!options_.add_rival_particles || !last_search_ || last_search_->rivals.empty() || weighted.empty()) return {};
  const LookAlikeOptions& s = options_.look_alikes;
  std::vector<Pose2> unheld;
  for (const LookAlikePlace& r : last_search_->rivals) {
    double held = 0.0;
    for (const PoseHypothesis& h : hypotheses_) {
      if (std::hypot(h.pose.x - r.pose.x, h.pose.y - r.pose.y) <= s.suppression_xy_m &&
          std::abs(angle_diff(h.pose.theta, r.pose.theta)) <= s.suppression_theta_rad) {
        held += h.weight;
      }
    }
    if (held < options_.min_rival_weight) unheld.push_back(r.pose);
  }
  if (unheld.empty()) return {};
  std::vector<double> weights;
  weights.reserve(weighted.size());
  double total = 0.0;
  for (const Particle& p : weighted) total += p.weight;
  for (const Particle& p : weighted) {
    weights.push_back(total > 0.0 ? p.weight / total : 1.0 / static_cast<double>(weighted.size()));
  }
  std::vector<Pose2> poses;
  for (std::size_t i : low_variance_resample(weights, weighted.size(), rng_)) poses.push_back(weighted[i].pose);
  const std::size_t per_place = weighted.size();
  for (const Pose2& r : unheld) {
    for (std::size_t i = 0; i < per_place && poses.size() < static_cast<std::size_t>(kMaxParticles); ++i) {
      poses.push_back({r.x + rng_.gaussian(options_.rival_xy_std_m), r.y + rng_.gaussian(options_.rival_xy_std_m),
                       wrap_angle(r.theta + rng_.gaussian(options_.rival_theta_std_rad))});
    }
  }
  return poses;
}

}  // namespace botlab::slam
