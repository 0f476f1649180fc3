#pragma once
// Look-alike places: the poses on a known map where the robot's recent scans fit nearly as well
// as at the pose the filter has settled on. A particle filter cannot rule these out by itself:
// once resampling has emptied a rival place of particles (depletion), nothing tests it again,
// and a tight cloud on the wrong one of two look-alike maze corners looks exactly like a right
// convergence. So before the filter is declared confident, the map itself is searched.
//
// Recent scans: keyframes of the scan endpoints with their odometry poses (a new keyframe when the
// robot has moved keyframe_spacing_m or turned keyframe_spacing_rad since the one before the last;
// the newest scan always ends the list, at most max_keyframes), all placed in the newest scan's
// frame by odometry. Odometry over the last metres is accurate to centimetres, so the keyframes
// form one rigid local picture of what the robot has seen.
//
// Search (check()), in the spirit of Olson's correlative matching ("Real-time correlative scan
// matching", ICRA 2009), coarse over the whole free space, then fine around candidates:
//  1. coarse: up to coarse_endpoints of the recent endpoints (those within coarse_max_range_m of
//     the robot, evenly subsampled), scored at every free-space lattice position (coarse_xy_step_m)
//     and heading (coarse_theta_step_rad) as the count of endpoints landing on a cell within
//     coarse_fit_distance_m of an obstacle; the tolerance covers the lattice's half steps for an
//     endpoint within coarse_max_range_m. Poses scoring at least coarse_min_ratio times the
//     winner's own coarse score are candidates (non-maximum suppression within suppression_xy_m /
//     suppression_theta_rad, none within that of the winner, at most max_candidates, best first);
//  2. fine: each candidate and the winner climb the fine score (coordinate ascent, steps halving
//     from 0.04 m / 0.04 rad to 0.01): the mean over every recent endpoint of the sensor model's
//     per-ray log-likelihood (sensor_model.hpp, untempered), the measure the particle filter
//     weighs by, so that the search and the filter agree on which of two places is better (a
//     mean of exp(-d^2 / 2 sigma^2), tried first, forgives a wall that is missing altogether and
//     preferred a quarter-turned maze corner the filter had rightly dropped);
//  3. a candidate that ends off the free space (climbed into a wall or the unknown: the robot
//     cannot be there) is dropped; one that ends outside the winner's suppression zone is a rival unless the recent
//     scans tell it apart: its fine score is below the winner's by distinct_score_margin or more
//     [log-likelihood per endpoint], or the
//     endpoints the winner explains (within distinct_fit_m of an
//     obstacle) and the candidate clearly does not (beyond distinct_miss_m), at least
//     distinct_min_fraction of all and distinct_min_endpoints, and at least distinct_ratio times
//     the endpoints the candidate explains and the winner does not. Counted, not averaged: a
//     look-alike maze corner leaves whole walls unexplained, while a map drawn a few centimetres
//     off (the BotLab hexagon turned by pi lies ~3 cm from itself) moves every endpoint a
//     little and the mean fit of the two places swaps back and forth by 0.01-0.03 (measured on
//     sweep_drive_square: the half-turned pose scored up to 0.026 above the truth). Or by the
//     summed evidence: the tempered log-likelihood (the sensor model's log_likelihood_scale
//     times the sum over the recent endpoints, the scale of the filter's weights) at least
//     distinct_evidence_nats below the winner's and the mean at least distinct_min_mean_deficit
//     below, which grows with the endpoints seen (convex's rotational look-alike: 0.03-0.07 per
//     endpoint, 1.6 nats at 4 keyframes, 6 at 20) -- unless the candidate is near a place the
//     filter has believed in (`believed`, an earlier winner), where the evidence has changed
//     sides once already (the real log's half turn). Rivals closer than the suppression radii to
//     a better one are the same place.
// Everything is deterministic; the search reads the field only.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/global_localization.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

struct LookAlikeOptions {
  int max_keyframes = 20;
  double keyframe_spacing_m = 0.1;
  double keyframe_spacing_rad = 0.15;
  int endpoints_per_keyframe = 60;  // kept per scan, evenly spaced over its endpoints
  double coarse_xy_step_m = 0.1;    // rounded to whole map cells
  double coarse_theta_step_rad = 0.05;
  int coarse_endpoints = 100;
  double coarse_max_range_m = 3.0;
  double coarse_fit_distance_m = 0.15;
  double coarse_min_ratio = 0.8;
  int max_candidates = 32;
  double suppression_xy_m = 0.25;
  double suppression_theta_rad = 0.25;
  double distinct_score_margin = 0.1;
  // Told apart by the summed evidence: the sensor model's tempered (log_likelihood_scale)
  // log-likelihood summed over the recent endpoints at least distinct_evidence_nats below the
  // winner's, with a mean deficit of at least distinct_min_mean_deficit per endpoint (0 disables),
  // unless the candidate is a place the filter has believed in (check()'s `believed`, within
  // believed_xy_m / believed_theta_rad): see the header.
  double distinct_evidence_nats = 3.0;
  double distinct_min_mean_deficit = 0.03;
  double believed_xy_m = 0.4;
  double believed_theta_rad = 0.3;
  double distinct_fit_m = 0.1;    // an endpoint explained: this near an obstacle
  double distinct_miss_m = 0.25;  // clearly not explained: this far
  double distinct_min_fraction = 0.02;
  int distinct_min_endpoints = 10;
  double distinct_ratio = 3.0;

  void check() const;  // throws std::invalid_argument naming the field
};

struct LookAlikePlace {
  Pose2 pose;          // of the newest scan
  double score = 0.0;  // the fine score: mean log-likelihood per recent endpoint
  // Rivals: recent endpoints the winner explains and this place clearly does not, and the reverse.
  std::size_t winner_only = 0;
  std::size_t place_only = 0;
  // The winner's tempered log-likelihood over the recent endpoints minus this place's [nats].
  double evidence_deficit = 0.0;
  bool believed = false;  // near a place the filter has believed in (check()'s `believed`)
};

struct LookAlikeResult {
  LookAlikePlace winner;               // the winner after the fine climb
  std::vector<LookAlikePlace> rivals;  // best first
  std::size_t candidates = 0;          // coarse candidates refined
  std::size_t coarse_poses = 0;        // lattice poses scored
  std::size_t endpoints = 0;           // recent endpoints the fine score uses
  int places() const { return 1 + static_cast<int>(rivals.size()); }
};

class LookAlikeSearch {
 public:
  // The coarse lattice is the free space's cells at coarse_xy_step_m; the coarse fit mask comes
  // from `field` (built from `map`).
  LookAlikeSearch(const OccupancyGrid& map, const LikelihoodField& field, const FreeSpace& space,
                  LookAlikeOptions options = {});

  // The newest scan: its odometry pose and its endpoints in the robot frame.
  void add_scan(const Pose2& odometry_pose, const std::vector<Point2>& endpoints_robot);
  void clear() { keyframes_.clear(); }
  std::size_t keyframes() const { return keyframes_.size(); }

  // The recent endpoints in the newest scan's frame.
  std::vector<Point2> recent_endpoints() const;
  // The fine score of the recent scans with the newest at `pose`.
  double score(const LikelihoodField& field, const Pose2& pose) const;
  // The look-alikes of `winner` (a pose of the newest scan). `believed`: poses of the newest scan
  // at places the filter has believed in (see distinct_evidence_nats). Precondition: a scan was
  // added.
  LookAlikeResult check(const LikelihoodField& field, const Pose2& winner,
                        const std::vector<Pose2>& believed = {}) const;

  const LookAlikeOptions& options() const { return options_; }

 private:
  struct Keyframe {
    Pose2 odometry;
    std::vector<Point2> endpoints;
  };
  double fine_score(const LikelihoodField& field, const std::vector<Point2>& points, const Pose2& pose) const;
  LookAlikePlace climb(const LikelihoodField& field, const std::vector<Point2>& points, const Pose2& start) const;
  std::size_t coarse_hits(const std::vector<Point2>& points, const Pose2& pose) const;
  // The steps of check().
  // The endpoints of the coarse search: the near ones (within coarse_max_range_m; heading errors
  // move far ones too much), evenly subsampled to coarse_endpoints.
  std::vector<Point2> coarse_endpoints(const std::vector<Point2>& points) const;
  // Every lattice position at every coarse heading where at most `allowed_misses` of `coarse`
  // miss the fit mask, most hits first (ties in search order); `coarse_poses` counts the poses tried.
  std::vector<Pose2> coarse_candidates(const std::vector<Point2>& coarse, std::size_t allowed_misses,
                                       std::size_t& coarse_poses) const;
  // `candidate` climbed to its best fine score, or nullopt when it climbs onto the winner, out
  // of the free space, or to a place the scans tell apart from the winner (`winner_d`: each
  // point's distance to the map's obstacles with the newest scan at the winner).
  std::optional<LookAlikePlace> refine_candidate(const LikelihoodField& field, const std::vector<Point2>& points,
                                                 const std::vector<double>& winner_d, const LookAlikePlace& winner,
                                                 const Pose2& candidate, const std::vector<Pose2>& believed) const;
  bool in_free_space(const Pose2& pose) const;  // on a cell of the free space (`space`)

  LookAlikeOptions options_;
  std::deque<Keyframe> keyframes_;
  std::vector<Point2> lattice_;     // coarse positions (cell centres)
  std::vector<uint8_t> fit_mask_;   // per map cell: within coarse_fit_distance_m of an obstacle
  std::vector<uint8_t> free_mask_;  // per map cell: in the free space the filter spreads over
  int width_ = 0, height_ = 0;
  double meters_per_cell_ = 0.05;
  Point2 origin_;
};

}  // namespace botlab::slam
