#pragma once
// Trajectory error against ground truth, both given on one clock (the caller maps clocks; see
// pose_clocks.hpp). For every estimate inside the truth's time span the truth is interpolated at
// the estimate's time; estimates where the two truth samples around it are more than
// max_truth_gap_s apart are skipped (the truth is missing there). The default 1 s
// bridges the OptiTrack dropouts of the 2017 logs (up to 0.76 s), as the data README's numbers do.
#include <cstddef>
#include <optional>
#include <vector>

#include "botlab/common/pose2.hpp"

namespace botlab::evaluation {

enum class TrajectoryAlignment {
  kNone,       // the truth is in the estimate's frame
  kFirstPose,  // the truth is moved rigidly so its pose at the first compared estimate's time
               // equals that estimate (for a truth system with its own frame, e.g. OptiTrack)
  kBestFit,    // the truth is moved by the rigid motion that best fits its positions to the
               // estimate's (least squares over every compared estimate: the closed-form 2-D case
               // of B. K. P. Horn, "Closed-form solution of absolute orientation using unit
               // quaternions", JOSA A 4(4), 1987, as in the TUM benchmark's absolute trajectory
               // error). Removes a frame offset the estimate cannot know (e.g. a prior map's frame).
};

struct TrajectoryCompareOptions {
  double max_truth_gap_s = 1.0;
  TrajectoryAlignment alignment = TrajectoryAlignment::kNone;
  // Where, in the robot frame [m], the truth system's tracked point sits. The truth is moved
  // from that point to the robot origin (p - R(theta) * point) before alignment; pair a
  // non-zero point with kFirstPose, since the truth frame was zeroed at the tracked point.
  Point2 truth_tracked_point;
};

// One compared estimate and the truth at its time (in the estimate's frame).
struct PoseResidual {
  TimestampUs utime = 0;
  Pose2 estimate;
  Pose2 truth;
};

struct TrajectoryErrors {
  std::size_t compared = 0;  // estimates compared
  std::size_t skipped = 0;   // estimates outside the truth's span or over a truth gap
  double rms_x_m = 0.0;
  double rms_y_m = 0.0;
  double rms_distance_m = 0.0;
  double rms_heading_rad = 0.0;
  double max_distance_m = 0.0;
  StampedPose2 final_estimate;  // the last compared estimate
  Pose2 final_truth;            // the truth at its time
  double final_distance_m = 0.0;
  double final_heading_rad = 0.0;       // |angle difference|
  std::vector<PoseResidual> residuals;  // every compared estimate, in order
};

// The pose of a trajectory (sorted by utime) at time t, interpolated between the samples around
// it; nullopt outside its span or where those samples are more than max_gap_us apart.
std::optional<Pose2> pose_at(const std::vector<StampedPose2>& poses, TimestampUs t, TimestampUs max_gap_us);

// A truth pose of the tracked point (see TrajectoryCompareOptions) moved to the rotation centre.
Pose2 at_rotation_centre(const Pose2& truth, Point2 tracked_point);

// `estimate` and `truth` sorted by utime. compared == 0 when nothing overlaps.
TrajectoryErrors compare_trajectories(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                      const TrajectoryCompareOptions& options = {});

// A truth position and the estimate's position it is compared with.
struct PositionPair {
  Point2 truth;
  Point2 estimate;
};

// The rigid motion A minimising sum |A(truth_k) - estimate_k|^2 (kBestFit's closed form: the
// centroids, then the rotation from the cross-covariance of the centred positions); rotation 0
// when the truth positions do not determine one (all equal). nullopt for no pairs.
std::optional<Pose2> best_fit_alignment(const std::vector<PositionPair>& pairs);

// The rigid motion taking truth poses into the estimate's frame under `options.alignment`
// (identity for kNone), as compare_trajectories applies it; nullopt when nothing overlaps.
std::optional<Pose2> truth_alignment(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                     const TrajectoryCompareOptions& options = {});

// The tracked point of a truth system (see TrajectoryCompareOptions), found from the robot's
// turns in place: while `motion` (e.g. odometry, on the truth's clock) shows rotation above
// 0.3 rad/s with translation below 0.02 m/s, the tracked point circles the rotation centre, so
// p_i = c_k + R(theta_i) * point for each turn k. Least squares over every such truth sample,
// the centres c_k eliminated by subtracting each turn's means. nullopt without such turns.
std::optional<Point2> estimate_tracked_point(const std::vector<StampedPose2>& truth,
                                             const std::vector<StampedPose2>& motion);

// The largest distance [m] of any pose from the first one (drift of a robot standing still).
double max_drift_m(const std::vector<StampedPose2>& poses);

}  // namespace botlab::evaluation
