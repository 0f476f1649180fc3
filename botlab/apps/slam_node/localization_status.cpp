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
                e.confident ? "confident" : "lost confidence", static_cast<unsigned long long>(e.scan), e.t_s, e.pose.x,
                e.pose.y, e.pose.theta, 100.0 * e.spread.weight_near, o.near_radius_m, o.near_heading_rad,
                e.spread.near_position_std_m, e.spread.near_heading_std_rad, 100.0 * e.fit_fraction,
                e.spread.particles);
  return line;
}

std::string describe(const HypothesesRecord& r, std::size_t shown) {
  char head[96];
  std::snprintf(head, sizeof head, "slam: hypotheses at scan %llu (%.2f s): %zu mode%s",
                static_cast<unsigned long long>(r.scan), r.t_s, r.hypotheses.size(),
                r.hypotheses.size() == 1 ? "" : "s");
  std::string line = head;
  for (std::size_t i = 0; i < r.hypotheses.size() && i < shown; ++i) {
    const slam::PoseHypothesis& h = r.hypotheses[i];
    char part[128];
    std::snprintf(part, sizeof part, "%s (%.3f, %.3f, %.3f) %.0f%% fit %.0f%%", i == 0 ? ";" : ",", h.pose.x, h.pose.y,
                  h.pose.theta, 100.0 * h.weight, 100.0 * std::max(h.fit_fraction, 0.0));
    line += part;
  }
  return line;
}

std::string describe(const AmbiguityEvent& e) {
  char head[96];
  if (e.places <= 1) {
    std::snprintf(head, sizeof head, "slam: look-alikes ruled out at scan %llu (%.2f s)",
                  static_cast<unsigned long long>(e.scan), e.t_s);
    return head;
  }
  std::snprintf(head, sizeof head, "slam: localization ambiguous at scan %llu (%.2f s): %d places:",
                static_cast<unsigned long long>(e.scan), e.t_s, e.places);
  std::string line = head;
  for (std::size_t i = 0; i < e.poses.size() && i < 4; ++i) {
    char part[96];
    std::snprintf(part, sizeof part, "%s (%.3f, %.3f, %.3f) score %.3f", i == 0 ? "" : ",", e.poses[i].pose.x,
                  e.poses[i].pose.y, e.poses[i].pose.theta, e.poses[i].score);
    line += part;
  }
  if (e.poses.size() > 4) line += ", ...";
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
    const double t_s = us_to_seconds(o.utime - *first_utime_);
    if (!o.hypotheses.empty() && hypotheses_every_ > 0 && (scans_ - 1) % hypotheses_every_ == 0) {
      hypotheses_.push_back({scans_, t_s, o.hypotheses});
      if (print) *print << describe(hypotheses_.back()) << std::endl;
    }
    if (o.confidence && o.confidence->searched && o.look_alikes) {
      const int places = o.confidence->places;
      if (places != places_) {
        AmbiguityEvent a;
        a.scan = scans_;
        a.t_s = t_s;
        a.places = places;
        a.poses.push_back(o.look_alikes->winner);
        a.poses.insert(a.poses.end(), o.look_alikes->rivals.begin(), o.look_alikes->rivals.end());
        ambiguity_.push_back(a);
        if (print) *print << describe(a) << std::endl;
      }
      places_ = places;
    }
    if (o.confidence && o.confidence->became_confident) places_ = 1;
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
  j["ambiguity"] = nlohmann::json::array();
  for (const AmbiguityEvent& a : ambiguity_) {
    nlohmann::json poses = nlohmann::json::array();
    for (const slam::LookAlikePlace& p : a.poses) poses.push_back({p.pose.x, p.pose.y, p.pose.theta, p.score});
    j["ambiguity"].push_back({{"scan", a.scan}, {"t_s", a.t_s}, {"places", a.places}, {"poses", poses}});
  }
  j["ambiguous_at_end"] = !confident_ && places_ > 1;
  j["hypotheses"] = nlohmann::json::array();
  for (const HypothesesRecord& r : hypotheses_) {
    nlohmann::json modes = nlohmann::json::array();
    for (const slam::PoseHypothesis& h : r.hypotheses) {
      modes.push_back({{"pose", {h.pose.x, h.pose.y, h.pose.theta}},
                       {"weight", h.weight},
                       {"fit_fraction", h.fit_fraction},
                       {"position_std_m", h.position_std_m},
                       {"heading_std_rad", std::isfinite(h.heading_std_rad) ? h.heading_std_rad : -1.0},
                       {"particles", h.particles}});
    }
    j["hypotheses"].push_back({{"scan", r.scan}, {"t_s", r.t_s}, {"modes", modes}});
  }
  j["particles"] = {{"first", first_particles_}, {"max", max_particles_}, {"final", final_particles_}};
  j["fit_while_confident"] = {{"scans", fit_scans_},
                              {"min", fit_scans_ ? fit_min_ : -1.0},
                              {"mean", fit_scans_ ? fit_sum_ / static_cast<double>(fit_scans_) : -1.0}};
  const slam::LocalizationConfidenceOptions& o = options_;
  j["options"] = {{"max_position_std_m", o.max_position_std_m},
                  {"max_heading_std_rad", o.max_heading_std_rad},
                  {"near_radius_m", o.near_radius_m},
                  {"near_heading_rad", o.near_heading_rad},
                  {"min_weight_near", o.min_weight_near},
                  {"scans_to_confirm", o.scans_to_confirm},
                  {"lose_factor", o.lose_factor},
                  {"min_weight_near_to_keep", o.min_weight_near_to_keep},
                  {"scans_to_lose", o.scans_to_lose},
                  {"fit_distance_m", o.fit_distance_m},
                  {"min_fit_fraction", o.min_fit_fraction},
                  {"min_fit_fraction_to_keep", o.min_fit_fraction_to_keep}};
  return j;
}

}  // namespace botlab
