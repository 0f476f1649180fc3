#pragma once
// When a particle filter's estimate can be trusted: a convergence test on the weighted particle
// set, with hysteresis, for global localization (the filter starts spread over the map and must
// say when it has found the robot) and for noticing that a tracked estimate has been lost.
//
// A scan *passes* when the weighted set (weights before resampling, so injected particles and
// resampling noise do not count) is
//   - tight: weighted position spread sqrt(E|p - mean|^2) <= max_position_std_m and circular
//     heading spread sqrt(-2 ln R) <= max_heading_std_rad (R the weighted mean resultant
//     length of the headings; Mardia & Jupp, Directional Statistics, 2.3.4), and
//   - unimodal around the estimate: at least min_weight_near of the weight lies within
//     near_radius_m and near_heading_rad of the filter's estimate. A cloud split between two
//     poses (a symmetric room) fails this even when each part is tight, because the estimate
//     (a weighted mean) lies between them or on one of them.
// The monitor becomes confident after scans_to_confirm passing scans in a row. Once confident
// it stays so until scans_to_lose scans in a row fail the looser keep test (spreads up to
// lose_factor times the limits, weight near the estimate at least min_weight_near_to_keep).
//
// What the test cannot know: in a world with a symmetry (a square room, the 2-fold symmetric
// BotLab hexagon) a filter whose particles have all drifted into the wrong symmetric mode is
// tight and unimodal, and the test says confident. Only the map can tell, and it does not.
#include <cstdint>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/slam/particle_filter.hpp"

namespace botlab::slam {

struct LocalizationConfidenceOptions {
  double max_position_std_m = 0.05;
  double max_heading_std_rad = 0.05;
  double near_radius_m = 0.1;
  double near_heading_rad = 0.1;
  double min_weight_near = 0.95;
  int scans_to_confirm = 3;
  double lose_factor = 2.0;            // >= 1
  double min_weight_near_to_keep = 0.8;  // <= min_weight_near
  int scans_to_lose = 3;

  void check() const;  // throws std::invalid_argument naming the bad field
};

// Spread of a weighted particle set. Weights need not be normalised (all-zero weights count
// every particle equally).
struct CloudSpread {
  Pose2 mean;                    // weighted mean, circular mean for the heading
  double position_std_m = 0.0;   // sqrt(sum w |p - mean|^2 / sum w)
  double heading_std_rad = 0.0;  // circular standard deviation sqrt(-2 ln R); +inf when R = 0
  double weight_near = 0.0;      // fraction of the weight within the radii of `center`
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
  int streak = 0;                 // consecutive passing scans (unconfident) or failing keep tests (confident)
  uint64_t scans = 0;             // scans seen, this one included
  CloudSpread spread;
};

class LocalizationConfidence {
 public:
  explicit LocalizationConfidence(LocalizationConfidenceOptions options = {});

  // One scan: the weighted particle set and the filter's estimate from it.
  const ConfidenceStatus& update(const std::vector<Particle>& weighted, const Pose2& estimate);
  // Back to unconfident with no history (e.g. the filter was re-initialised).
  void reset();

  const ConfidenceStatus& status() const { return status_; }
  const LocalizationConfidenceOptions& options() const { return options_; }

 private:
  LocalizationConfidenceOptions options_;
  ConfidenceStatus status_;
};

}  // namespace botlab::slam
