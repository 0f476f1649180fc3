#pragma once
// A 2-D pose graph and its optimisation: nodes are robot poses, edges are measured relative
// motions with their information matrices (the front end's scan-to-map matches between
// consecutive nodes, loop closures between distant ones). Optimisation is sparse pose
// adjustment (K. Konolige, G. Grisetti, R. Kuemmerle, W. Burgard, B. Limketkai, R. Vincent,
// "Efficient sparse pose adjustment for 2D mapping", IROS 2010): minimise over the node poses
//   sum_e rho_e( || L_e^T (z_e^-1 (x_i^-1 x_j)) ||^2 )
// where z_e is the measured motion from node i to j, (.) the (x, y, theta) error of the residual
// motion with theta wrapped, L_e L_e^T the edge's information and rho_e a robust loss (Huber for
// loop closures, so one wrong closure cannot drag the map; none for sequential edges). The first
// node is held fixed: it defines the map frame. Levenberg-Marquardt with a sparse Cholesky
// (Ceres); an edge's error is evaluated in the frame of node i, as SPA does.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "botlab/common/pose2.hpp"

namespace botlab::slam {

struct PoseGraphEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  Pose2 measurement;  // the motion from node `from` to node `to`, in `from`'s frame
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // inverse covariance of (x, y, theta)
  bool loop_closure = false;                                  // robust loss
};

// An edge's information matrix from its measurement covariance: the inverse, symmetrised.
Eigen::Matrix3d information_of(const Eigen::Matrix3d& covariance);
// A covariance of (x, y, theta) given in axes turned by theta from the map's, in the map's axes
// (R cov R^T with R the rotation by theta in the x-y block); theta -> -theta goes back.
Eigen::Matrix3d rotated_covariance(const Eigen::Matrix3d& covariance, double theta);

struct PoseGraphOptions {
  int max_iterations = 50;
  double huber_scale = 1.0;  // of the loop closures' loss, in standard deviations of their error

  void check() const;  // throws std::invalid_argument naming the field
};

struct PoseGraphSummary {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  bool converged = false;
};

class PoseGraph {
 public:
  explicit PoseGraph(PoseGraphOptions options = {});

  // Adds a node at `pose` (the current estimate); returns its index.
  std::size_t add_node(const Pose2& pose);
  // Adds an edge between existing nodes (throws std::out_of_range otherwise, and
  // std::invalid_argument for an information matrix that is not symmetric positive definite).
  void add_edge(const PoseGraphEdge& edge);
  // Drops every edge after the first `count` (the ones added since the graph had that many).
  void truncate_edges(std::size_t count) {
    if (count < edges_.size()) edges_.resize(count);
  }

  // Optimises every node but the first; poses() holds the result.
  PoseGraphSummary optimize();

  std::size_t size() const { return poses_.size(); }
  const std::vector<Pose2>& poses() const { return poses_; }
  const Pose2& pose(std::size_t node) const { return poses_.at(node); }
  void set_pose(std::size_t node, const Pose2& pose) { poses_.at(node) = pose; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  std::size_t loop_closures() const;

 private:
  PoseGraphOptions options_;
  std::vector<Pose2> poses_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace botlab::slam
