#pragma once
// The scan-matched proposal of a particle filter: particles predicted by the odometry model are
// moved to where the motion prior and the scan agree, and reweighted so the filter stays a
// correct importance sampler.
//
// G. Grisetti, C. Stachniss, W. Burgard, "Improved techniques for grid mapping with
// Rao-Blackwellized particle filters", IEEE T-RO 23(1), 2007, section IV: when the scan is far
// more informative than the odometry (sparse scans, a long way between them), sampling from the
// motion model wastes almost every particle; the proposal should be p(x | scan, motion), which
// is peaked around the scan-matched pose. Here both parts are Gaussian in (x, y, theta):
//   prior      N(mu_p, S_p)  the predicted particles' moments (floored: a still robot's cloud);
//   scan match N(mu_m, S_m)  the scan matcher's pose and covariance (scan_matcher.hpp);
//   proposal   N(mu_q, S_q)  their product: S_q = (S_p^-1 + S_m^-1)^-1,
//                            mu_q = mu_p + S_q S_m^-1 (mu_m - mu_p)  (headings relative to mu_p).
// Each predicted particle x moves by the affine map x' = mu_q + L_q L_p^-1 (x - mu_p) (L the
// Cholesky factors), which carries a sample of the prior into a sample of the proposal while
// keeping the particles' diversity and their order; its importance weight is multiplied by
// prior(x') / proposal(x'), i.e. its log weight gains
//   -1/2 [(x' - mu_p)^T S_p^-1 (x' - mu_p) - (x' - mu_q)^T S_q^-1 (x' - mu_q)].
// When the scan adds little (S_m much wider than S_p: dense scans, good odometry, the BotLab
// arena) the map is nearly the identity and the filter is the plain odometry-proposal MCL.
#include <vector>

#include <Eigen/Core>

#include "botlab/common/pose2.hpp"
#include "botlab/slam/particle_filter.hpp"

namespace botlab::slam {

struct PoseGaussian {
  Pose2 mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // of (x [m], y [m], theta [rad])
};

// Weighted mean (circular in heading) and covariance of a particle set, each standard deviation
// at least the floor given. Precondition: particles is not empty.
PoseGaussian particle_moments(const std::vector<Particle>& particles, double min_xy_std_m, double min_theta_std_rad);

class ScanMatchedProposal {
 public:
  // `prior` and `match` must have positive-definite covariances (throws std::invalid_argument).
  ScanMatchedProposal(const PoseGaussian& prior, const Pose2& match_pose, const Eigen::Matrix3d& match_covariance);

  const PoseGaussian& prior() const { return prior_; }
  const PoseGaussian& proposal() const { return proposal_; }
  // The particle pose x moved into the proposal (see the header).
  Pose2 move(const Pose2& predicted) const;
  // The squared Mahalanobis distance between the match and the prior mean under the sum of
  // their covariances (how surprising the match is).
  double match_mahalanobis2() const { return match_mahalanobis2_; }
  // log prior(x') - log proposal(x') for a moved pose x'.
  double log_weight_correction(const Pose2& moved) const;

 private:
  PoseGaussian prior_;
  PoseGaussian proposal_;
  Eigen::Matrix3d prior_information_;
  Eigen::Matrix3d proposal_information_;
  Eigen::Matrix3d map_;  // L_q L_p^-1
  double match_mahalanobis2_ = 0.0;
};

}  // namespace botlab::slam
