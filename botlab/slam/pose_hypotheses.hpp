#pragma once
// The modes of a weighted particle set: where the filter thinks the robot may be, one entry per
// place, with the weight the set gives it. A global-localization filter that has not converged
// holds several such places (look-alike corners of a maze, the two halves of a symmetric room);
// its single weighted-mean estimate lies between them and says nothing.
//
// Method: a discrete mean shift on a histogram of (x, y, heading), the heading wrapped (bins of
// bin_xy_m x bin_xy_m x bin_theta_rad; the heading circle has round(2 pi / bin_theta_rad) bins):
// each occupied bin's density is the weight of its 3 x 3 x 3 neighbourhood, each bin points to
// the neighbour of highest density (itself when none is higher; ties go to the lower bin key),
// and the bins that lead to the same local maximum form one mode ("quick shift", Vedaldi &
// Soatto, ECCV 2008, on a grid: the mean shift's basins of attraction). Modes whose weighted
// means lie within merge_xy_m and merge_theta_rad of a heavier one join it, heaviest first. Each
// mode's pose is its particles' weighted mean (circular mean for the heading), its spreads are
// theirs (as measure_cloud computes them). O(N log N) in the particles, deterministic (no
// random draw, no dependence on hash order).
#include <cstddef>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/slam/particle_filter.hpp"

namespace botlab::slam {

struct HypothesisOptions {
  double bin_xy_m = 0.1;
  double bin_theta_rad = 0.1;    // the heading circle is split into round(2 pi / this) bins
  double merge_xy_m = 0.2;       // modes this close in position ...
  double merge_theta_rad = 0.2;  // ... and heading are one place
  void check() const;            // throws std::invalid_argument naming the field
};

struct PoseHypothesis {
  Pose2 pose;                    // weighted mean of the mode's particles
  double weight = 0.0;           // fraction of the set's weight
  double position_std_m = 0.0;   // sqrt(sum w |p - pose|^2 / sum w) over the mode's particles
  double heading_std_rad = 0.0;  // circular standard deviation sqrt(-2 ln R)
  std::size_t particles = 0;
  double fit_fraction = -1.0;  // the scan's fit at `pose` when the caller scores it (-1: not scored)
};

// Every mode of the set, heaviest first (weights need not be normalised; all-zero or non-finite
// totals count every particle equally). Empty for an empty set.
std::vector<PoseHypothesis> cluster_particles(const std::vector<Particle>& particles, const HypothesisOptions& options);

}  // namespace botlab::slam
