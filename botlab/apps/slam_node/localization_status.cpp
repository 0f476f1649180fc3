#include "botlab/apps/slam_node/localization_status.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace botlab {

std::string describe(const ConfidenceEvent& e, const slam::LocalizationConfidenceOptions& o) {
  char line[320];
  std::snprintf(line, sizeof line,
                "slam: localization %s at scan %llu (%.2f s): pose (%.3f, %.3f, %.3f), %.0f%% of the weight within "
                "%.2f m / %.2f rad (spread there %.3f m / %.3f rad), fit %.0f%%, %zu particles",
                e.confident ? "confident" : "lost confidence", static_cast<unsigned long long>(e.scan), e.t_s,
                e.pose.x, e.pose.y, e.pose.theta, 100.0 * e.spread.weight_near, o.near_radius_m, o.near_heading_rad,
                e.spread.near_position_std_m, e.spread.near_heading_std_rad, 100.0 * e.fit_fraction,
                e.spread.particles);
  return line;
}

void ConfidenceTracker::observe(const std::vector<slam::ScanOutcome>& outcomes, std::ostream* print) {
  for (const slam::ScanOutcome& o : outcomes) {
    ++scans_;
    // The set the scan weighted (the initial spread on the first), and the set after it.
    const std::size_t weighted = o.confidence ? o.confidence->spread.particles : o.particles;
    if (!first_utime_) {
      first_utime_ = o.utime;
      first_particles_ = weighted;
    }
    max_particles_ = std::max({max_particles_, weighted, o.particles});
    final_particles_ = o.particles;
    if (o.confidence && o.confidence->confident) {
      fit_min_ = std::min(fit_min_, o.confidence->fit_fraction);
      fit_sum_ += o.confidence->fit_fraction;
      ++fit_scans_;
    }
    if (!o.confidence || !(o.confidence->became_confident || o.confidence->lost_confidence)) continue;
    confident_ = o.confidence->confident;
    ConfidenceEvent e;
    e.scan = scans_;
    e.utime = o.utime;
    e.t_s = us_to_seconds(o.utime - *first_utime_);
    e.confident = o.confidence->became_confident;
    e.pose = o.pose;
    e.spread = o.confidence->spread;
    e.fit_fraction = o.confidence->fit_fraction;
    events_.push_back(e);
    if (print) *print << describe(e, options_) << std::endl;
  }
}

std::optional<ConfidenceEvent> ConfidenceTracker::first_confident() const {
  for (const ConfidenceEvent& e : events_) {
    if (e.confident) return e;
  }
  return std::nullopt;
}

nlohmann::json ConfidenceTracker::to_json() const {
  nlohmann::json j;
  const std::optional<ConfidenceEvent> first = first_confident();
  j["confident_at_scan"] = first ? nlohmann::json(first->scan) : nlohmann::json(nullptr);
  j["confident_at_s"] = first ? nlohmann::json(first->t_s) : nlohmann::json(nullptr);
  j["confident_at_end"] = confident_;
  j["scans"] = scans_;
  j["events"] = nlohmann::json::array();
  for (const ConfidenceEvent& e : events_) {
    auto finite = [](double v) { return std::isfinite(v) ? v : -1.0; };
    j["events"].push_back({{"event", e.confident ? "confident" : "lost"},
                           {"scan", e.scan},
                           {"utime", e.utime},
                           {"t_s", e.t_s},
                           {"pose", {e.pose.x, e.pose.y, e.pose.theta}},
                           {"weight_near", e.spread.weight_near},
                           {"near_position_std_m", finite(e.spread.near_position_std_m)},
                           {"near_heading_std_rad", finite(e.spread.near_heading_std_rad)},
                           {"position_std_m", e.spread.position_std_m},
                           {"heading_std_rad", finite(e.spread.heading_std_rad)},
                           {"fit_fraction", e.fit_fraction},
                           {"particles", e.spread.particles}});
  }
  j["particles"] = {{"first", first_particles_}, {"max", max_particles_}, {"final", final_particles_}};
  j["fit_while_confident"] = {{"scans", fit_scans_},
                              {"min", fit_scans_ ? fit_min_ : -1.0},
                              {"mean", fit_scans_ ? fit_sum_ / static_cast<double>(fit_scans_) : -1.0}};
  const slam::LocalizationConfidenceOptions& o = options_;
  j["options"] = {{"max_position_std_m", o.max_position_std_m}, {"max_heading_std_rad", o.max_heading_std_rad},
                  {"near_radius_m", o.near_radius_m},           {"near_heading_rad", o.near_heading_rad},
                  {"min_weight_near", o.min_weight_near},       {"scans_to_confirm", o.scans_to_confirm},
                  {"lose_factor", o.lose_factor},               {"min_weight_near_to_keep", o.min_weight_near_to_keep},
                  {"scans_to_lose", o.scans_to_lose},           {"fit_distance_m", o.fit_distance_m},
                  {"min_fit_fraction", o.min_fit_fraction},     {"min_fit_fraction_to_keep", o.min_fit_fraction_to_keep}};
  return j;
}

}  // namespace botlab
