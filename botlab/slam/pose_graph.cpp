#include "botlab/slam/pose_graph.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

namespace botlab::slam {

void PoseGraphOptions::check() const {
  if (max_iterations < 1 || max_iterations > 10000) {
    throw std::invalid_argument("pose graph: max_iterations must be in 1..10000");
  }
  if (!(huber_scale > 0.0) || !std::isfinite(huber_scale)) {
    throw std::invalid_argument("pose graph: huber_scale must be positive");
  }
}

namespace {

PoseGraphOptions checked(PoseGraphOptions o) {
  o.check();
  return o;
}

// The whitened error of one edge: L^T (z^-1 (x_i^-1 x_j)) as (x, y, theta).
struct RelativePoseError {
  Pose2 measurement;
  Eigen::Matrix3d sqrt_information;  // L^T

  template <typename T>
  bool operator()(const T* xi, const T* xj, T* residual) const {
    using std::cos;
    using std::sin;
    // x_i^-1 x_j in the frame of node i.
    const T ci = cos(xi[2]), si = sin(xi[2]);
    const T dx = xj[0] - xi[0], dy = xj[1] - xi[1];
    const T rel_x = ci * dx + si * dy, rel_y = -si * dx + ci * dy;
    const T rel_t = xj[2] - xi[2];
    // z^-1 (rel): the motion left over after the measured one.
    const double cz = std::cos(measurement.theta), sz = std::sin(measurement.theta);
    const T ex = cz * (rel_x - measurement.x) + sz * (rel_y - measurement.y);
    const T ey = -sz * (rel_x - measurement.x) + cz * (rel_y - measurement.y);
    using std::atan2;
    const T raw = rel_t - measurement.theta;
    const T et = atan2(sin(raw), cos(raw));  // wrapped into (-pi, pi], smooth in the angle
    for (int r = 0; r < 3; ++r) {
      residual[r] = sqrt_information(r, 0) * ex + sqrt_information(r, 1) * ey + sqrt_information(r, 2) * et;
    }
    return true;
  }
};

}  // namespace

PoseGraph::PoseGraph(PoseGraphOptions options) : options_(checked(options)) {}

Eigen::Matrix3d rotated_covariance(const Eigen::Matrix3d& covariance, double theta) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 0) = std::cos(theta);
  r(0, 1) = -std::sin(theta);
  r(1, 0) = std::sin(theta);
  r(1, 1) = std::cos(theta);
  return r * covariance * r.transpose();
}

Eigen::Matrix3d information_of(const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix3d info = covariance.inverse();
  return 0.5 * (info + info.transpose());
}

std::size_t PoseGraph::add_node(const Pose2& pose) {
  poses_.push_back(pose);
  return poses_.size() - 1;
}

void PoseGraph::add_edge(const PoseGraphEdge& edge) {
  if (edge.from >= poses_.size() || edge.to >= poses_.size() || edge.from == edge.to) {
    throw std::out_of_range("pose graph: edge " + std::to_string(edge.from) + " -> " + std::to_string(edge.to) +
                            " needs two distinct existing nodes (" + std::to_string(poses_.size()) + " nodes)");
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(edge.information);
  if (!edge.information.allFinite() || !edge.information.isApprox(edge.information.transpose()) ||
      llt.info() != Eigen::Success) {
    throw std::invalid_argument("pose graph: an edge's information matrix must be symmetric positive definite");
  }
  edges_.push_back(edge);
}

std::size_t PoseGraph::loop_closures() const {
  std::size_t n = 0;
  for (const PoseGraphEdge& e : edges_) n += e.loop_closure;
  return n;
}

PoseGraphSummary PoseGraph::optimize() {
  PoseGraphSummary summary;
  if (poses_.size() < 2 || edges_.empty()) return summary;
  std::vector<double> values(3 * poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    values[3 * i] = poses_[i].x;
    values[3 * i + 1] = poses_[i].y;
    values[3 * i + 2] = poses_[i].theta;
  }
  ceres::Problem problem;
  for (const PoseGraphEdge& e : edges_) {
    const Eigen::LLT<Eigen::Matrix3d> llt(e.information);
    const Eigen::Matrix3d sqrt_information = llt.matrixL().transpose();
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 3, 3, 3>(
        new RelativePoseError{e.measurement, sqrt_information});
    ceres::LossFunction* loss = e.loop_closure ? new ceres::HuberLoss(options_.huber_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, &values[3 * e.from], &values[3 * e.to]);
  }
  problem.SetParameterBlockConstant(&values[0]);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options_.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    poses_[i] = Pose2{values[3 * i], values[3 * i + 1], values[3 * i + 2]}.wrapped();
  }
  summary.iterations = static_cast<int>(result.iterations.size());
  summary.initial_cost = result.initial_cost;
  summary.final_cost = result.final_cost;
  summary.converged = result.termination_type == ceres::CONVERGENCE;
  return summary;
}

}  // namespace botlab::slam
