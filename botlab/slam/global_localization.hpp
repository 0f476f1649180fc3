#pragma once
// Global localization's start: where on a known map the robot may be, and a particle set spread
// evenly over it (Probabilistic Robotics 8.3.3: MCL with the initial belief uniform over the
// poses of the map; the filter, augmented MCL and KLD-sampling do the rest, see
// particle_filter.hpp, and localization_confidence.hpp says when it has converged).
//
// Free space: the map's free cells (log-odds < 0) whose centre lies at least min_clearance_m from
// every obstacle cell of the likelihood field (log-odds >= the sensor model's threshold): the
// robot's centre cannot be inside a wall, and a particle there would only be thrown away.
//
// The spread is stratified (PR 4.3.4's low-variance idea applied to the initial draw): the free
// cells, in raster order, are split into `count` equal strata by one random offset, so every cell
// gets floor or ceil(count / cells) particles when count >= cells and no cell gets two when
// count < cells; a cell's particles have evenly spaced headings (one random offset per cell) and
// uniform positions inside it. A uniform random draw of the same count leaves ~e^-m of the
// cells empty (m particles per cell on average) and clumps the rest.
#include <cstddef>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/common/random.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

struct GlobalLocalizationOptions {
  // Particles of the initial spread. With KLD-sampling on, later resamplings keep between the
  // filter's num_particles and kld.max_particles.
  int initial_particles = 100000;
  // Free cells nearer an obstacle than this are not robot poses [m] (the MBot's footprint radius
  // is 0.1 m; half of it leaves room for a map drawn a little off).
  double min_clearance_m = 0.05;
  bool stratified = true;  // false: every particle an independent uniform draw over free space
  // While the filter is not confident (localization_confidence.hpp), each update tempers the
  // scan's likelihood to keep an effective sample size of at least min_effective_particles, but
  // at most max_ess_fraction of the particles (FilterUpdateControl), and resampled particles
  // are roughened by these standard deviations. The fraction matters once KLD-sampling has
  // shrunk the set: holding a 500-particle cloud at an ESS of 200 would let a scan shift the
  // weight between two modes only a little, and the filter would take tens of scans to drop a
  // mode the scans have already ruled out.
  double min_effective_particles = 1000.0;
  double max_ess_fraction = 0.1;
  double roughen_xy_m = 0.02;
  double roughen_theta_rad = 0.02;
  // When the filter loses confidence, or its cloud is tight on a pose the scans do not fit
  // (ConfidenceStatus::mismatch), a fresh spread of initial_particles joins the particles
  // (sensor resetting in the sense of Lenser & Veloso, "Sensor resetting localization for
  // poorly modelled mobile robots", ICRA 2000: start again from the measurements when the
  // belief no longer explains them; augmented MCL's injection is too slow for a wrong mode
  // that explains the scans almost as well as the truth).
  bool respread_when_lost = true;

  void check() const;  // throws std::invalid_argument naming the bad field
};

class FreeSpace {
 public:
  // The free cells of `map` at least min_clearance_m from the obstacles of `field` (which must
  // have been built from `map`). Throws std::invalid_argument when there is none.
  FreeSpace(const OccupancyGrid& map, const LikelihoodField& field, double min_clearance_m);

  std::size_t num_cells() const { return cells_.size(); }
  const std::vector<CellIndex>& cells() const { return cells_; }

  // One pose: a uniform cell, a uniform point in it, a uniform heading.
  Pose2 sample(Rng& rng) const;
  // `count` poses spread as the header describes (stratified) or drawn independently.
  std::vector<Pose2> spread(std::size_t count, bool stratified, Rng& rng) const;
  // sample() as a PoseSampler (for augmented-MCL injection); copies the cell list.
  PoseSampler sampler() const;

 private:
  Pose2 in_cell(const CellIndex& cell, double heading_rad, Rng& rng) const;

  std::vector<CellIndex> cells_;
  double meters_per_cell_ = 0.05;
  Point2 origin_;
};

}  // namespace botlab::slam
