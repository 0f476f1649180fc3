#pragma once
// What the slam program says about localization confidence (slam::LocalizationConfidence): a
// line when the filter becomes confident and when it loses confidence, offline and live, and
// the record that goes into the --report JSON (scans and time to the first confidence, the
// events, the particle counts).
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "botlab/slam/slam_core.hpp"

namespace botlab {

struct ConfidenceEvent {
  uint64_t scan = 0;       // 1-based count of processed scans
  TimestampUs utime = 0;   // the scan's utime (robot clock)
  double t_s = 0.0;        // since the first processed scan's utime
  bool confident = false;  // true: became confident; false: lost it
  Pose2 pose;
  slam::CloudSpread spread;
  double fit_fraction = 0.0;
};

// Global localization's hypotheses at one scan (while not confident), and a look-alike search's
// verdict (issue 17).
struct HypothesesRecord {
  uint64_t scan = 0;
  double t_s = 0.0;
  std::vector<slam::PoseHypothesis> hypotheses;
};
struct AmbiguityEvent {
  uint64_t scan = 0;
  double t_s = 0.0;
  int places = 1;                           // 1: the look-alikes were ruled out
  std::vector<slam::LookAlikePlace> poses;  // the winner first, then its rivals
};
// "slam: hypotheses at scan 10 (0.90 s): 2 modes; (0.512, -0.204, 1.571) 61% fit 98%, (...) 39% fit 97%"
std::string describe(const HypothesesRecord& record, std::size_t shown = 3);
// "slam: localization ambiguous at scan 8 (0.70 s): 2 places: (0.5, -0.6, 0.3) score 0.870, (...)"
// or "slam: look-alikes ruled out at scan 20 (1.90 s)".
std::string describe(const AmbiguityEvent& event);

// The event's line, e.g. "slam: localization confident at scan 7 (0.60 s): pose (0.512, -0.204,
// 1.571), 99% of the weight within 0.10 m / 0.10 rad (spread there 0.021 m / 0.015 rad), fit
// 100%, 1340 particles".
std::string describe(const ConfidenceEvent& event, const slam::LocalizationConfidenceOptions& options);

class ConfidenceTracker {
 public:
  // Hypotheses are printed and logged every hypotheses_every_scans scans while not confident.
  explicit ConfidenceTracker(slam::LocalizationConfidenceOptions options, uint64_t hypotheses_every_scans = 10)
      : options_(options), hypotheses_every_(hypotheses_every_scans) {}

  // The scans processed by one node call, in order; each event is also written to `print`.
  void observe(const std::vector<slam::ScanOutcome>& outcomes, std::ostream* print);

  const std::vector<ConfidenceEvent>& events() const { return events_; }
  const std::vector<AmbiguityEvent>& ambiguity_events() const { return ambiguity_; }
  const std::vector<HypothesesRecord>& hypotheses_log() const { return hypotheses_; }
  // The first event that made the filter confident, if any.
  std::optional<ConfidenceEvent> first_confident() const;
  bool confident() const { return confident_; }
  uint64_t scans() const { return scans_; }

  // {"confident_at_scan", "confident_at_s" (null when never), "confident_at_end", "scans",
  //  "events": [...], "particles": {"first" (weighted by the first scan), "max", "final" (after the
  //  last scan)}, "fit_while_confident": {"scans",
  //  "min", "mean"}, "ambiguity": [{"scan", "t_s", "places", "poses": [[x, y, theta, score]...]}],
  //  "ambiguous_at_end", "hypotheses": [{"scan", "t_s", "modes": [{"pose", "weight", "fit_fraction",
  //  "position_std_m", "heading_std_rad", "particles"}]}], "options": {...}}
  nlohmann::json to_json() const;

 private:
  slam::LocalizationConfidenceOptions options_;
  std::vector<ConfidenceEvent> events_;
  uint64_t hypotheses_every_ = 10;
  std::vector<AmbiguityEvent> ambiguity_;
  std::vector<HypothesesRecord> hypotheses_;
  int places_ = 1;  // the last search's verdict
  std::optional<TimestampUs> first_utime_;
  uint64_t scans_ = 0;
  bool confident_ = false;
  std::size_t first_particles_ = 0, max_particles_ = 0, final_particles_ = 0;
  // Fit fractions (ConfidenceStatus::fit_fraction) of the scans while confident.
  double fit_min_ = 1.0, fit_sum_ = 0.0;
  uint64_t fit_scans_ = 0;
};

}  // namespace botlab
