#pragma once
// When a particle filter's estimate can be trusted: a convergence test on the weighted particle
// set, with hysteresis, for global localization (the filter starts spread over the map and must
// say when it has found the robot) and for noticing that a tracked estimate has been lost.
//
// A scan *passes* when the weighted set (weights before resampling, so injected particles and
// resampling noise do not count)
//   - holds its weight near the estimate: at least min_weight_near of it within near_radius_m
//     and near_heading_rad of the filter's estimate (the filter's own belief that it is within
//     those bounds). A cloud split between two poses (a symmetric room) fails, because the
//     estimate (a weighted mean) lies between them or on one of them;
//   - is tight there: the particles within those bounds have a weighted position spread
//     sqrt(E|p - mean|^2) <= max_position_std_m and a circular heading spread sqrt(-2 ln R) <=
//     max_heading_std_rad (R the weighted mean resultant length of their headings; Mardia &
//     Jupp, Directional Statistics, 2.3.4). Measured on the near part only: over the whole set,
//     a 2% remnant at the opposite heading alone makes a circular spread of 0.3 rad, which is
//     the weight test's business, not this one's;
//   - and, when min_fit_fraction > 0, fits the map: at least min_fit_fraction of the scan's
//     scored endpoints, placed with the estimate, within fit_distance_m of an obstacle (the
//     likelihood field's distance). A tight cloud on the wrong pose usually fits worse.
// The monitor becomes confident after scans_to_confirm passing scans in a row. Once confident
// it stays so until scans_to_lose scans in a row fail the looser keep test (near spreads up to
// lose_factor times the limits, weight near the estimate at least min_weight_near_to_keep, fit
// at least min_fit_fraction_to_keep). A cloud that is tight and unimodal but fails the keep fit
// for scans_to_lose scans in a row, confident or not, is flagged a mismatch: the particles agree
// on a pose the scans do not fit (the filter converged on the wrong place).
//
// What the particles cannot know: in a world with a symmetry (a square room, the 2-fold symmetric
// BotLab hexagon) or with look-alike places (a maze's repeated corners), a filter whose particles
// have all drifted into the wrong place is tight and unimodal. So two more conditions (issue 17):
//   - one mode holds nearly all the weight: the heaviest mode of the set (pose_hypotheses.hpp)
//     at least min_mode_weight of it;
//   - no other place explains the recent scans nearly as well: when a scan completes the
//     confirm streak, the caller's place count (look_alikes.hpp: the map searched for poses
//     where the recent scans fit nearly as well as at the winner) must be 1. More places make
//     the status *ambiguous* (places = their number) and restart the streak, so the search
//     runs again only after scans_to_confirm more passing scans; while ambiguous and not
//     passing (the weight split between the places), it runs every recheck_ambiguous_scans
//     scans. Ambiguity ends when a search finds one place (or at confidence).
#include <cstdint>
#include <functional>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/pose_hypotheses.hpp"

namespace botlab::slam {

struct LocalizationConfidenceOptions {
  double max_position_std_m = 0.05;
  double max_heading_std_rad = 0.05;
  double near_radius_m = 0.1;
  double near_heading_rad = 0.1;
  double min_weight_near = 0.95;
  int scans_to_confirm = 3;
  double lose_factor = 2.0;              // >= 1
  double min_weight_near_to_keep = 0.8;  // <= min_weight_near
  int scans_to_lose = 3;
  // The scan must fit the map at the estimate: at least min_fit_fraction of its scored endpoints
  // within fit_distance_m of an obstacle (0: no fit test). Kept while at least
  // min_fit_fraction_to_keep fit. On sweep_drive_square at the right pose, 99.4% of the
  // endpoints fit on average, 86.5% on the worst scan, at least 94% over any 3 scans in a row.
  double fit_distance_m = 0.1;
  double min_fit_fraction = 0.95;
  double min_fit_fraction_to_keep = 0.9;
  // The heaviest mode's share of the weight to pass (0: no mode test; see the header).
  double min_mode_weight = 0.95;
  int recheck_ambiguous_scans = 10;

  void check() const;  // throws std::invalid_argument naming the bad field
};

// Spread of a weighted particle set, as a whole and near a centre. Weights need not be
// normalised (all-zero weights count every particle equally).
struct CloudSpread {
  Pose2 mean;                    // weighted mean, circular mean for the heading
  double position_std_m = 0.0;   // sqrt(sum w |p - mean|^2 / sum w)
  double heading_std_rad = 0.0;  // circular standard deviation sqrt(-2 ln R); +inf when R = 0
  double weight_near = 0.0;      // fraction of the weight within the radii of `center`
  // The same spreads over the particles within the radii only (about their own weighted mean);
  // +inf when none is.
  double near_position_std_m = 0.0;
  double near_heading_std_rad = 0.0;
  std::size_t particles = 0;
};

// Precondition: particles not empty.
CloudSpread measure_cloud(const std::vector<Particle>& particles, const Pose2& center, double near_radius_m,
                          double near_heading_rad);

struct ConfidenceStatus {
  bool confident = false;
  bool became_confident = false;  // on this scan
  bool lost_confidence = false;   // on this scan
  bool passed = false;            // this scan passed the confirm test
  bool mismatch = false;          // on this scan: tight, but the scans have not fit (see above)
  int streak = 0;                 // consecutive passing scans (unconfident) or failing keep tests (confident)
  uint64_t scans = 0;             // scans seen, this one included
  CloudSpread spread;
  double fit_fraction = 1.0;  // of this scan's endpoints at the estimate
  double mode_weight = 1.0;   // the heaviest mode's share of the weight (as given)
  bool ambiguous = false;     // the last place search found more than one place
  int places = 0;             // places found by the last search (0: none yet)
  bool searched = false;      // the place count was asked for on this scan
};

// Places on the map that explain the recent scans about as well as the winner (1: none but it).
using PlaceCount = std::function<int()>;

class LocalizationConfidence {
 public:
  explicit LocalizationConfidence(LocalizationConfidenceOptions options = {});

  // One scan: the weighted particle set, the filter's estimate from it, and the fraction of the
  // scan's endpoints that fit the map at the estimate (see fit_distance_m).
  // With `count_places`, becoming confident also needs one place (see the header); `top_mode` is
  // the heaviest mode (its weight must reach min_mode_weight; nullptr: no mode test).
  const ConfidenceStatus& update(const std::vector<Particle>& weighted, const Pose2& estimate,
                                 double fit_fraction = 1.0, const PlaceCount* count_places = nullptr,
                                 const PoseHypothesis* top_mode = nullptr);
  // Back to unconfident with no history (e.g. the filter was re-initialised).
  void reset();

  const ConfidenceStatus& status() const { return status_; }
  const LocalizationConfidenceOptions& options() const { return options_; }

 private:
  LocalizationConfidenceOptions options_;
  ConfidenceStatus status_;
  int misfit_streak_ = 0;
  int since_search_ = 0;  // scans since the last place search, while ambiguous
};

}  // namespace botlab::slam
