#pragma once
// Global localization's hypotheses (issue 17): the places a filter that has not converged
// believes in, and the check that no other place of the map explains the recent scans about as
// well before the filter may say "confident".
//  - update(): the weighted set's modes (pose_hypotheses.hpp), heaviest first, the first
//    `reported` of them with the scan's fit at their poses (the fraction of endpoints within the
//    confidence test's fit distance of an obstacle);
//  - count_places(): the map searched for look-alikes of the heaviest mode (look_alikes.hpp);
//    returns 1 + the rivals found, for LocalizationConfidence. The winners of every search so
//    far (moved by odometry to the newest scan) are the places the filter has believed in: a
//    rival at one of them is not told apart by the summed evidence alone (the filter went
//    there once, so the evidence has already changed sides; on the real sweep_drive_square
//    log the half-turned pose leads the truth by 0.04-0.1 per endpoint on single scans of the
//    first leg, after the truth led by 0.01-0.02 while the robot stood);
//  - with_rivals(): when the search found rivals the particles do not hold (depletion emptied
//    them), the set to continue with: the current set resampled (low variance, its own count),
//    plus as many particles again around each such rival (Gaussian, rival_*_std), all equally
//    weighted, so the filter weighs the places against each other on the next scans instead of
//    trusting the survivor. A rival is held when the modes within the search's suppression
//    radii of it carry at least min_rival_weight.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/global_localization.hpp"
#include "botlab/slam/look_alikes.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/pose_hypotheses.hpp"
#include "botlab/common/random.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

struct HypothesisTrackerOptions {
  HypothesisOptions modes;
  LookAlikeOptions look_alikes;
  bool search_look_alikes = true;  // false: confidence as before issue 17 (particles only)
  int reported = 5;                // hypotheses kept per scan (with their fits)
  bool add_rival_particles = true;
  double rival_xy_std_m = 0.03;
  double rival_theta_std_rad = 0.03;
  double min_rival_weight = 0.05;

  void check() const;  // throws std::invalid_argument naming the field
};

class HypothesisTracker {
 public:
  HypothesisTracker(const OccupancyGrid& map, const LikelihoodField& field, const FreeSpace& space,
                    HypothesisTrackerOptions options, uint64_t seed);  // draws from the run's "hypotheses" stream

  // Every scan: its odometry pose and endpoints (robot frame), for the look-alike search.
  void add_scan(const Pose2& odometry_pose, const std::vector<Point2>& endpoints_robot);
  // The modes of `weighted` (see the header); also kept as hypotheses().
  const std::vector<PoseHypothesis>& update(const std::vector<Particle>& weighted, const LikelihoodField& field,
                                            const std::vector<Point2>& endpoints_robot, double fit_distance_m);
  // Searches the map for look-alikes of the heaviest hypothesis (1 without a search or a scan).
  int count_places(const LikelihoodField& field);
  // The particles to continue with after a search that found rivals the set does not hold;
  // empty when there is none to add.
  std::vector<Pose2> with_rivals(const std::vector<Particle>& weighted);

  const std::vector<PoseHypothesis>& hypotheses() const { return hypotheses_; }
  const std::optional<LookAlikeResult>& last_search() const { return last_search_; }
  // The winners of the searches so far, moved by odometry to the newest scan (oldest first).
  std::vector<Pose2> believed() const;
  uint64_t searches() const { return searches_; }
  const HypothesisTrackerOptions& options() const { return options_; }

 private:
  HypothesisTrackerOptions options_;
  LookAlikeSearch search_;
  Rng rng_;
  std::vector<PoseHypothesis> hypotheses_;
  std::optional<LookAlikeResult> last_search_;
  uint64_t searches_ = 0;
  struct Believed {
    Pose2 place;     // the winner's pose at its search
    Pose2 odometry;  // the odometry pose of that scan
  };
  std::vector<Believed> believed_;  // at most kMaxBelieved, oldest first
  static constexpr std::size_t kMaxBelieved = 64;
  Pose2 odometry_;  // of the newest scan
};

}  // namespace botlab::slam
