#pragma once
// Odometry synthesized from a reference trajectory: the odometry model of Probabilistic
// Robotics (Thrun, Burgard, Fox 2005), section 5.4, table 5.6 (sample_motion_model_odometry),
// run forwards: each reference motion is decomposed into rot1 (turn towards the direction of
// travel), trans (drive), rot2 (turn to the final heading); each part is perturbed by
// zero-mean Gaussian noise; the odometry pose integrates the perturbed motions.
//
// Decomposition of the motion from pose a to pose b, with d = b's position in a's frame
// (a.between(b)) and dtheta = wrap(b.theta - a.theta):
//   |d| >= min_trans_for_heading_m:  rot1 = atan2(d.y, d.x), trans = |d|, lateral = 0;
//       when |rot1| > 90 deg the move is backwards: rot1 -= pi * sign(rot1), trans = -|d|
//       (reversing is a backward translation, never a half turn there and back);
//   |d| <  min_trans_for_heading_m:  a pure rotation: rot1 = 0, and the few millimetres are
//       kept as they are in a's frame, trans = d.x, lateral = d.y (the direction of so short a
//       move is noise, so it must not become a large rot1 / rot2 pair);
//   rot2 = wrap(dtheta - rot1).
// Noise: with |t| = |d| (the translation's length), standard deviations
//   sigma_rot1  = sqrt((rot_std_per_rad * rot1)^2 + (rot_std_per_m * |t|)^2)
//   sigma_trans = sqrt((trans_std_per_m * |t|)^2 + trans_std_per_rad^2 * (rot1^2 + rot2^2))
//   sigma_rot2  = sqrt((rot_std_per_rad * rot2)^2 + (rot_std_per_m * |t|)^2)
// (PR's variances with alpha1 = rot_std_per_rad^2, alpha2 = rot_std_per_m^2,
// alpha3 = trans_std_per_m^2, alpha4 = trans_std_per_rad^2), and
//   rot1' = rot1 + N(0, sigma_rot1),  rot2' = rot2 + N(0, sigma_rot2),
//   the translation vector (trans, lateral) scaled by (|t| + N(0, sigma_trans)) / |t|
//   (for |t| = 0: trans' = N(0, sigma_trans), lateral' = 0).
// The odometry pose after the motion: heading phi = theta + rot1', position += R(phi)
// (trans', lateral'), heading phi + rot2'. Three draws per motion, in the order rot1, trans,
// rot2, from one seeded generator: the same seed gives the same odometry. With zero noise the
// odometry reproduces the reference exactly (to rounding).
#include <cstdint>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/random.hpp"

namespace botlab::carmen {

struct OdometryNoiseOptions {
  double trans_std_per_m = 0.05;          // sigma of trans per metre driven [m/m] (5 %)
  double rot_std_per_rad = 0.05;          // sigma of rot1, rot2 per radian turned [rad/rad] (5 %)
  double rot_std_per_m = 0.0;             // sigma of rot1, rot2 per metre driven [rad/m]
  double trans_std_per_rad = 0.0;         // sigma of trans per radian turned [m/rad]
  double min_trans_for_heading_m = 0.01;  // shorter moves are pure rotations [m]

  void check() const;  // throws std::invalid_argument naming the field (negative, non-finite)
};

struct OdometryMotion {
  double rot1_rad = 0.0;
  double trans_m = 0.0;    // negative when driving backwards
  double lateral_m = 0.0;  // nonzero only in a pure rotation's few millimetres
  double rot2_rad = 0.0;
};

struct OdometryMotionStd {
  double rot1_rad = 0.0;
  double trans_m = 0.0;
  double rot2_rad = 0.0;
};

OdometryMotion decompose_motion(const Pose2& from, const Pose2& to, double min_trans_for_heading_m);
Pose2 apply_motion(const Pose2& start, const OdometryMotion& motion);  // theta wrapped
OdometryMotionStd motion_noise_std(const OdometryMotion& motion, const OdometryNoiseOptions& options);
OdometryMotion perturb_motion(const OdometryMotion& motion, const OdometryNoiseOptions& options, Rng& rng);

// Odometry poses, one per reference pose: the first equals reference[0], each next one is the
// previous odometry pose moved by the perturbed reference motion.
std::vector<Pose2> synthesize_odometry(const std::vector<Pose2>& reference, const OdometryNoiseOptions& options,
                                       uint64_t seed);

}  // namespace botlab::carmen
