#pragma once
// Scan-to-map matching: where a scan fits best in a likelihood field, how sure that is, and
// whether the scene pins the pose down in every direction.
//
// Two stages, as in E. Olson, "Real-time correlative scan matching" (ICRA 2009) followed by a
// local least-squares refinement (W. Hess, D. Kohler, H. Rapp, D. Andor, "Real-time loop closure
// in 2D LIDAR SLAM", ICRA 2016, section IV: correlative search, then a Ceres solve on the
// interpolated grid):
//  1. Correlative search: every pose on a lattice over a window around the initial guess (x, y
//     steps of one cell, heading steps that move the far endpoints by about one cell) is scored
//     by the scan's summed per-ray log-likelihood in the field (sensor_model.hpp); the best lattice
//     pose lands within a cell of the optimum, inside the refinement's basin, even when the guess
//     is several cells off. Exhaustive, coarse-to-fine in heading (the window is the guess's own
//     uncertainty, small in the front end; loop closure searches large windows elsewhere).
//  2. Refinement: Levenberg-Marquardt (Ceres) on the endpoints' distances to the nearest obstacle,
//     bicubically interpolated in the field's clipped distance table: minimises
//     sum_k d(T p_k)^2 over T in SE(2) (a point-to-distance-field ICP). Endpoints farther than
//     the clip distance have zero gradient: they are outliers and do not pull.
//  Covariance: the Gauss-Newton approximation at the optimum, s^2 (J^T J)^-1, with s^2 the
//  residuals' variance (sum d^2 / (n - 3)) and J the n x 3 Jacobian of the distances, inflated by
//  `correlation_inflation` because neighbouring rays of one scan are far from independent (the
//  same reason sensor_model.hpp tempers its log-likelihood), and floored.
//  Degeneracy: the eigenvalues of the translational block of J^T J (per endpoint); a ratio of the
//  smallest to the largest below `degenerate_eigen_ratio` means the scene constrains the position
//  along one direction only (a featureless corridor): the result says so and gives that direction.
#include <algorithm>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/parallel_loop.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {

struct ScanMatcherOptions {
  // Search window half-widths used when the caller gives none [m, rad].
  double window_xy_m = 0.15;
  double window_theta_rad = 0.05;
  // Limits on a window the caller derives from its uncertainty (the front end's 3 sigma).
  double min_window_xy_m = 0.05;
  double max_window_xy_m = 1.0;
  double min_window_theta_rad = 0.01;
  double max_window_theta_rad = 0.35;
  // Heading step of the search: the angle that moves an endpoint at the scan's 90th-percentile
  // range by one cell, clamped to [min, max].
  double min_theta_step_rad = 0.0017;  // 0.1 deg
  double max_theta_step_rad = 0.0175;  // 1 deg
  int max_refine_iterations = 20;
  double correlation_inflation = 10.0;  // covariance x this (neighbouring rays are correlated)
  double min_xy_std_m = 0.005;          // covariance floors
  double min_theta_std_rad = 0.002;
  // Inlier: an endpoint within this distance of an obstacle after refinement [m].
  double inlier_distance_m = 0.1;
  // A usable match needs at least this many endpoints and this fraction of inliers.
  std::size_t min_endpoints = 20;
  double min_inlier_fraction = 0.5;
  double degenerate_eigen_ratio = 0.02;
  // Threads the correlative search scores its headings on (0 = all cores, 1 = the caller's
  // only): the result is the same for every count.
  int num_threads = 0;

  void check() const;  // throws std::invalid_argument naming the field
  // Raises the window limits so that a search window of these half-widths is not clamped.
  void admit_window(double xy_m, double theta_rad) {
    max_window_xy_m = std::max(max_window_xy_m, xy_m);
    max_window_theta_rad = std::max(max_window_theta_rad, theta_rad);
  }
};

struct ScanMatchWindow {
  double xy_m = 0.0;  // half-width in x and in y
  double theta_rad = 0.0;
};

struct ScanMatchResult {
  Pose2 pose;                                                // the refined pose
  Pose2 search_pose;                                         // the correlative search's best lattice pose
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // of (x, y, theta) [m^2, rad^2]
  double search_log_likelihood = 0.0;                        // the best lattice pose's summed per-ray log-likelihood
  std::size_t endpoints = 0;
  std::size_t inliers = 0;      // endpoints within inlier_distance_m after refinement
  double rms_distance_m = 0.0;  // of the refined endpoints' clipped distances
  std::size_t candidates = 0;   // lattice poses scored
  bool degenerate = false;      // constrained along one direction only (see header)
  Point2 weak_direction;        // unit vector of the least-constrained direction
  bool usable = false;          // enough endpoints and inliers

  double inlier_fraction() const {
    return endpoints ? static_cast<double>(inliers) / static_cast<double>(endpoints) : 0.0;
  }
};

class ScanMatcher {
 public:
  explicit ScanMatcher(ScanMatcherOptions options = {});

  // Matches `endpoints` (in the robot frame) in `field` around `guess` within `window` (the
  // options' default window when its sizes are 0; clamped to the options' limits).
  ScanMatchResult match(const LikelihoodField& field, const std::vector<Point2>& endpoints, const Pose2& guess,
                        ScanMatchWindow window = {}) const;

  // The refinement and covariance alone, from `start` (stage 2).
  ScanMatchResult refine(const LikelihoodField& field, const std::vector<Point2>& endpoints, const Pose2& start) const;

  const ScanMatcherOptions& options() const { return options_; }

 private:
  ScanMatcherOptions options_;
  ParallelLoop loop_;
};

// The endpoints (robot frame) that land, at `pose`, within `radius_cells` of a cell `map` has
// observed (log-odds != 0, free or occupied); all of them when fewer than `min_kept` would
// remain. Matching only these removes a bias of scan-to-map matching: an endpoint in never-seen
// space scores the far value wherever it is put, except where a shift drags it onto the mapped
// part, so a scan entering new territory (a corridor driven for the first time, a local map that
// covers part of what the scan sees) is pulled toward the mapped part. The subset is fixed before
// the search, so every candidate pose is scored on the same endpoints.
std::vector<Point2> endpoints_on_observed_cells(const OccupancyGrid& map, const std::vector<Point2>& endpoints,
                                                const Pose2& pose, int radius_cells, std::size_t min_kept);

}  // namespace botlab::slam
