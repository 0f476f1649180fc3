#pragma once
// The odometry motion model of Probabilistic Robotics (Thrun, Burgard, Fox 2005), section 5.4,
// table 5.6: the motion between two odometry poses is decomposed into a rotation, a translation
// and a second rotation, each perturbed by zero-mean Gaussian noise whose variance grows with
// the squared size of the motion:
//   var(rot1)  = a1 * rot1^2  + a2 * trans^2
//   var(trans) = a3 * trans^2 + a4 * (rot1^2 + rot2^2)
//   var(rot2)  = a1 * rot2^2  + a2 * trans^2
// so the standard deviations are proportional to |rotation| and |translation| (zero motion,
// zero noise). a1 and a3 are BotLab's k1 and k2. The defaults (0.01: standard deviations of
// 10 % of each rotation and translation) were checked on sweep_drive_square with a grid over
// k1, k2 in {0.002, 0.005, 0.01, 0.02, 0.04} (and a2, a4 in {0, 0.001, 0.01}), seeds 1-3, scored
// by RMS and final error against TRUE_POSE in full SLAM and localization: every choice lay within
// 0.01 m of the others (the truth's own timing dominates); 0.005 was 0.003 m better in full SLAM
// and 0.005-0.01 m worse in localization, so 0.01 stays.
#include "botlab/common/pose2.hpp"
#include "botlab/common/random.hpp"

namespace botlab::slam {

// A motion as rotate (rot1), translate (trans, negative when driving backwards), rotate (rot2).
struct OdometryMotion {
  double rot1_rad = 0.0;
  double trans_m = 0.0;
  double rot2_rad = 0.0;
};

struct ActionModelOptions {
  double rot_var_per_rot2 = 0.01;      // a1 (k1) [rad^2 / rad^2]
  double rot_var_per_trans2 = 0.0;     // a2 [rad^2 / m^2]
  double trans_var_per_trans2 = 0.01;  // a3 (k2) [m^2 / m^2]
  double trans_var_per_rot2 = 0.0;     // a4 [m^2 / rad^2]
  // Below this translation [m] the direction of travel is noise, so the motion is taken as a
  // pure rotation (rot1 = 0, rot2 = the heading change).
  double min_trans_for_heading_m = 0.002;

  void check() const;  // throws std::invalid_argument for negative or non-finite values
};

// The decomposition of the motion from odometry pose `from` to `to`. A motion whose direction
// of travel is more than 90 degrees from the heading is a backward translation (trans < 0),
// so reversing does not appear as two half-turns.
OdometryMotion decompose_motion(const Pose2& from, const Pose2& to, double min_trans_for_heading_m);

// The pose reached from `start` by `motion` without noise.
Pose2 apply_motion(const Pose2& start, const OdometryMotion& motion);

class OdometryActionModel {
 public:
  explicit OdometryActionModel(ActionModelOptions options = {});

  struct NoiseStd {
    double rot1_rad = 0.0;
    double trans_m = 0.0;
    double rot2_rad = 0.0;
  };
  // The standard deviations the model draws for `motion`.
  NoiseStd noise_std(const OdometryMotion& motion) const;

  // One draw of the pose reached from `start` (PR table 5.6).
  Pose2 sample(const Pose2& start, const OdometryMotion& motion, Rng& rng) const;

  const ActionModelOptions& options() const { return options_; }

 private:
  ActionModelOptions options_;
};

}  // namespace botlab::slam
