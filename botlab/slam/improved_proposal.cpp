#include "botlab/slam/improved_proposal.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace botlab::slam {

namespace {

// (x, y, theta) of `pose` relative to `reference`, heading difference wrapped.
Eigen::Vector3d offset(const Pose2& pose, const Pose2& reference) {
  return {pose.x - reference.x, pose.y - reference.y, angle_diff(pose.theta, reference.theta)};
}

Pose2 shifted(const Pose2& reference, const Eigen::Vector3d& d) {
  return Pose2{reference.x + d(0), reference.y + d(1), reference.theta + d(2)}.wrapped();
}

Eigen::Matrix3d cholesky_factor(const Eigen::Matrix3d& covariance, const char* what) {
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success || !covariance.allFinite()) {
    throw std::invalid_argument(std::string("scan-matched proposal: ") + what + " covariance is not positive definite");
  }
  return llt.matrixL();
}

}  // namespace

PoseGaussian particle_moments(const std::vector<Particle>& particles, double min_xy_std_m, double min_theta_std_rad) {
  double sw = 0.0, sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  for (const Particle& p : particles) {
    sw += p.weight;
    sx += p.weight * p.pose.x;
    sy += p.weight * p.pose.y;
    sc += p.weight * std::cos(p.pose.theta);
    ss += p.weight * std::sin(p.pose.theta);
  }
  if (!(sw > 0.0)) sw = 1.0;
  PoseGaussian g;
  g.mean = {sx / sw, sy / sw, std::atan2(ss, sc)};
  g.covariance.setZero();
  for (const Particle& p : particles) {
    const Eigen::Vector3d d = offset(p.pose, g.mean);
    g.covariance += (p.weight / sw) * d * d.transpose();
  }
  g.covariance(0, 0) += min_xy_std_m * min_xy_std_m;
  g.covariance(1, 1) += min_xy_std_m * min_xy_std_m;
  g.covariance(2, 2) += min_theta_std_rad * min_theta_std_rad;
  return g;
}

ScanMatchedProposal::ScanMatchedProposal(const PoseGaussian& prior, const Pose2& match_pose,
                                         const Eigen::Matrix3d& match_covariance)
    : prior_(prior) {
  const Eigen::Matrix3d prior_factor = cholesky_factor(prior.covariance, "prior");
  cholesky_factor(match_covariance, "scan match");
  prior_information_ = prior.covariance.inverse();
  const Eigen::Matrix3d match_information = match_covariance.inverse();
  proposal_information_ = prior_information_ + match_information;
  proposal_.covariance = proposal_information_.inverse();
  proposal_.covariance = 0.5 * (proposal_.covariance + proposal_.covariance.transpose()).eval();
  const Eigen::Vector3d shift = proposal_.covariance * match_information * offset(match_pose, prior.mean);
  proposal_.mean = shifted(prior.mean, shift);
  map_ = cholesky_factor(proposal_.covariance, "proposal") * prior_factor.inverse();
  const Eigen::Vector3d innovation = offset(match_pose, prior.mean);
  match_mahalanobis2_ = innovation.dot((prior.covariance + match_covariance).inverse() * innovation);
}

Pose2 ScanMatchedProposal::move(const Pose2& predicted) const {
  return shifted(proposal_.mean, map_ * offset(predicted, prior_.mean));
}

double ScanMatchedProposal::log_weight_correction(const Pose2& moved) const {
  const Eigen::Vector3d dp = offset(moved, prior_.mean), dq = offset(moved, proposal_.mean);
  return -0.5 * (dp.dot(prior_information_ * dp) - dq.dot(proposal_information_ * dq));
}

}  // namespace botlab::slam
