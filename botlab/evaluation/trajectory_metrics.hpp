#pragma once
// Relative pose error and absolute trajectory error of an estimated trajectory against a truth.
//
// Both take the compared estimates of compare_trajectories / pose_errors (TrajectoryErrors::
// residuals): in time order on the chosen clock, each estimate paired with the truth interpolated
// at that estimate's time on that clock (moved to the rotation centre when asked; estimates inside
// a truth gap are not compared, so they are not in the list). Index i counts these compared
// estimates, not time: for SLAM_POSE, one estimate per processed scan, d counts scans; for
// ODOMETRY, d counts odometry messages (each counted once). A pair (i, i + d) may straddle a truth
// gap; mean_span_s says how far apart in time the pairs are.
//
//  - Relative pose error over d estimates (RPE; R. Kuemmerle et al., "On measuring the accuracy
//    of SLAM algorithms", Autonomous Robots 27(4), 2009; J. Sturm et al., "A benchmark for the
//    evaluation of RGB-D SLAM systems", IROS 2012): for every pair (i, i + d), the error of the
//    relative motion E = (T_i^-1 T_{i+d})^-1 (P_i^-1 P_{i+d}), with P the estimates and T the
//    truth; translation |(E.x, E.y)| [m] and rotation |E.theta| [rad]. Invariant to any rigid
//    motion of the truth (so to the alignment): it measures local consistency, whatever frame the
//    estimate lives in.
//  - Absolute trajectory error after the best rigid alignment (ATE; Sturm et al. 2012): the rigid
//    motion that best fits the truth positions to the estimate's (least squares, Horn's closed
//    form in 2-D, best_fit_alignment), then each estimate's position error against the moved
//    truth. Position only, as in the TUM benchmark.
//
// Too few compared estimates (RPE: fewer than d + 1; ATE: fewer than 2, where no rotation is
// determined) give a result that says so (enough_poses() false, statistics 0), never NaN.
#include <cstddef>
#include <iterator>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/evaluation/trajectory_comparison.hpp"

namespace botlab::evaluation {

struct ErrorStatistics {
  double mean = 0.0;
  double rms = 0.0;
  double max = 0.0;
};

// Mean, RMS and max of errors (each >= 0); all 0 for none.
ErrorStatistics error_statistics(const std::vector<double>& errors);

struct RelativePoseError {
  std::size_t step = 0;      // d, in compared estimates
  std::size_t poses = 0;     // compared estimates
  std::size_t pairs = 0;     // poses - d; 0 when poses <= d
  double mean_span_s = 0.0;  // mean time from estimate i to estimate i + d on the clock
  ErrorStatistics translation_m;
  ErrorStatistics rotation_rad;

  bool enough_poses() const { return pairs > 0; }
};

// RPE over `step` (>= 1, else std::invalid_argument) compared estimates.
RelativePoseError relative_pose_error(const std::vector<PoseResidual>& compared, std::size_t step);

struct AbsoluteTrajectoryError {
  static constexpr std::size_t kMinPoses = 2;
  std::size_t poses = 0;    // compared estimates
  Pose2 truth_to_estimate;  // the best-fit rigid motion applied to the truth
  ErrorStatistics position_m;

  bool enough_poses() const { return poses >= kMinPoses; }
};

AbsoluteTrajectoryError absolute_trajectory_error(const std::vector<PoseResidual>& compared);

// The steps botlab-log rms and the slam report print: one scan, twenty scans (issue 11's targets).
constexpr std::size_t kReportedRpeSteps[] = {1, 20};

struct TrajectoryMetrics {
  std::vector<RelativePoseError> relative;  // one per step, in the order asked
  AbsoluteTrajectoryError absolute;
};

TrajectoryMetrics trajectory_metrics(const std::vector<PoseResidual>& compared,
                                     const std::vector<std::size_t>& rpe_steps = {std::begin(kReportedRpeSteps),
                                                                                  std::end(kReportedRpeSteps)});

}  // namespace botlab::evaluation
