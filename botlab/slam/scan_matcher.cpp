#include "botlab/slam/scan_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "botlab/common/statistics.hpp"

namespace botlab::slam {

void ScanMatcherOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("scan matcher: ") + what);
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  require(positive(window_xy_m) && positive(window_theta_rad), "window_xy_m and window_theta_rad must be positive");
  require(positive(min_window_xy_m) && min_window_xy_m <= max_window_xy_m && std::isfinite(max_window_xy_m),
          "need 0 < min_window_xy_m <= max_window_xy_m");
  require(positive(min_window_theta_rad) && min_window_theta_rad <= max_window_theta_rad &&
              std::isfinite(max_window_theta_rad),
          "need 0 < min_window_theta_rad <= max_window_theta_rad");
  require(positive(min_theta_step_rad) && min_theta_step_rad <= max_theta_step_rad && std::isfinite(max_theta_step_rad),
          "need 0 < min_theta_step_rad <= max_theta_step_rad");
  require(max_refine_iterations >= 1 && max_refine_iterations <= 1000, "max_refine_iterations must be in 1..1000");
  require(num_threads >= 0 && num_threads <= 256, "num_threads must be in 0..256 (0 = all cores)");
  require(correlation_inflation >= 1.0 && std::isfinite(correlation_inflation), "correlation_inflation must be >= 1");
  require(positive(min_xy_std_m) && positive(min_theta_std_rad), "covariance floors must be positive");
  require(positive(inlier_distance_m), "inlier_distance_m must be positive");
  require(min_endpoints >= 3, "min_endpoints must be >= 3");
  require(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0, "min_inlier_fraction must be in [0, 1]");
  require(degenerate_eigen_ratio > 0.0 && degenerate_eigen_ratio < 1.0, "degenerate_eigen_ratio must be in (0, 1)");
}

namespace {

ScanMatcherOptions checked(ScanMatcherOptions o) {
  o.check();
  return o;
}

// The field's clipped distance at the endpoints placed by pose = (x, y, theta), bicubically
// interpolated: n residuals [m] for one 3-parameter block.
struct EndpointDistances {
  using Interpolator = ceres::BiCubicInterpolator<ceres::Grid2D<float, 1>>;
  const Interpolator* interpolator;
  const std::vector<Point2>* endpoints;
  double inv_cell;
  double origin_u;  // padded lattice coordinate of world x = 0: -origin.x / cell + offset
  double origin_v;

  template <typename T>
  bool operator()(const T* pose, T* residuals) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]), s = sin(pose[2]);
    for (std::size_t k = 0; k < endpoints->size(); ++k) {
      const Point2& p = (*endpoints)[k];
      const T wx = pose[0] + c * p.x - s * p.y;
      const T wy = pose[1] + s * p.x + c * p.y;
      interpolator->Evaluate(wy * inv_cell + origin_v, wx * inv_cell + origin_u, &residuals[k]);  // row, column
    }
    return true;
  }
};

// The range of the endpoint at rank floor(0.9 n) of the n endpoints (the last one for n < 10) [m];
// 0 for none. Deliberately this sample, not statistics.hpp's interpolated percentile(0.9): the
// heading step is a tuning constant, and the interpolated value (at most one rank lower) changed
// freiburg-079, seed 1, from ATE 0.064 m to 4.3 m (the README's building-scale numbers).
double percentile90_range(const std::vector<Point2>& endpoints) {
  std::vector<double> r;
  r.reserve(endpoints.size());
  for (const Point2& p : endpoints) r.push_back(std::hypot(p.x, p.y));
  const std::size_t rank = r.size() * 9 / 10;  // < n for every n >= 1
  return nth_smallest(std::move(r), rank).value_or(0.0);
}

// The largest number of lattice poses one search level scores; a wider window is searched at
// coarser steps first and then at full resolution around the best coarse pose.
constexpr double kMaxCandidatesPerLevel = 20000.0;

struct Lattice3 {
  int step_cells = 1;  // x, y step [field cells]
  double step_theta = 0.0;
  int half_xy = 0, half_theta = 0;  // steps each side
};

// The best lattice pose around `centre`; adds the poses scored to `candidates`. The headings are
// scored on `loop`'s threads (each writes only its own scores), the best chosen sequentially in
// the order heading, y, x: the result does not depend on the thread count.
Pose2 search_lattice(const LikelihoodField& field, const std::vector<Point2>& endpoints, const Pose2& centre,
                     const Lattice3& lattice, const ParallelLoop& loop, double& best_score, std::size_t& candidates) {
  const int side = 2 * lattice.half_xy + 1;
  const auto headings = static_cast<std::size_t>(2 * lattice.half_theta + 1);
  std::vector<std::vector<double>> scores(headings);
  loop.run(headings, 2, [&](std::size_t begin, std::size_t end) {
    for (std::size_t h = begin; h < end; ++h) {
      const double theta = centre.theta + (static_cast<int>(h) - lattice.half_theta) * lattice.step_theta;
      field.sum_log_likelihood_shifts(endpoints, {centre.x, centre.y, theta}, lattice.half_xy, lattice.step_cells,
                                      scores[h]);
    }
  });
  const double step_xy = lattice.step_cells * field.distance_lattice().meters_per_cell;
  Pose2 best = centre;
  best_score = -std::numeric_limits<double>::infinity();
  for (int it = -lattice.half_theta; it <= lattice.half_theta; ++it) {
    const std::vector<double>& heading_scores = scores[static_cast<std::size_t>(it + lattice.half_theta)];
    for (int iy = -lattice.half_xy; iy <= lattice.half_xy; ++iy) {
      for (int ix = -lattice.half_xy; ix <= lattice.half_xy; ++ix) {
        const double score =
            heading_scores[static_cast<std::size_t>((iy + lattice.half_xy) * side + ix + lattice.half_xy)];
        ++candidates;
        // Ties go to the pose nearest the centre (scanned first only for the centre itself).
        if (score > best_score + 1e-12 ||
            (std::abs(score - best_score) <= 1e-12 && std::abs(ix) + std::abs(iy) + std::abs(it) == 0)) {
          best_score = score;
          best = {centre.x + ix * step_xy, centre.y + iy * step_xy, centre.theta + it * lattice.step_theta};
        }
      }
    }
  }
  return best;
}

}  // namespace

ScanMatcher::ScanMatcher(ScanMatcherOptions options) : options_(checked(options)), loop_(options_.num_threads) {}

ScanMatchResult ScanMatcher::match(const LikelihoodField& field, const std::vector<Point2>& endpoints,
                                   const Pose2& guess, ScanMatchWindow window) const {
  if (!(window.xy_m > 0.0)) window.xy_m = options_.window_xy_m;
  if (!(window.theta_rad > 0.0)) window.theta_rad = options_.window_theta_rad;
  window.xy_m = std::clamp(window.xy_m, options_.min_window_xy_m, options_.max_window_xy_m);
  window.theta_rad = std::clamp(window.theta_rad, options_.min_window_theta_rad, options_.max_window_theta_rad);
  if (endpoints.size() < options_.min_endpoints || field.empty()) {
    ScanMatchResult none;
    none.pose = none.search_pose = guess;
    none.endpoints = endpoints.size();
    return none;
  }
  const double cell = field.distance_lattice().meters_per_cell;
  const double theta_step = std::clamp(cell / std::max(percentile90_range(endpoints), cell),
                                       options_.min_theta_step_rad, options_.max_theta_step_rad);
  Lattice3 fine{1, theta_step, static_cast<int>(std::ceil(window.xy_m / cell)),
                static_cast<int>(std::ceil(window.theta_rad / theta_step))};
  const double fine_count = std::pow(2.0 * fine.half_xy + 1.0, 2) * (2.0 * fine.half_theta + 1.0);
  std::size_t candidates = 0;
  double score = 0.0;
  Pose2 centre = guess;
  if (fine_count > kMaxCandidatesPerLevel) {
    // Coarse level: steps `factor` times the fine ones over the whole window (Olson's
    // multi-resolution search, without its exactness guarantee: the refinement follows).
    const int factor = static_cast<int>(std::ceil(std::cbrt(fine_count / kMaxCandidatesPerLevel)));
    const Lattice3 coarse{factor, theta_step * factor, (fine.half_xy + factor - 1) / factor,
                          (fine.half_theta + factor - 1) / factor};
    centre = search_lattice(field, endpoints, guess, coarse, loop_, score, candidates);
    fine.half_xy = fine.half_theta = factor;
  }
  const Pose2 best = search_lattice(field, endpoints, centre, fine, loop_, score, candidates);
  ScanMatchResult result = refine(field, endpoints, best);
  result.search_pose = best;
  result.search_log_likelihood = score;
  result.candidates = candidates;
  return result;
}

ScanMatchResult ScanMatcher::refine(const LikelihoodField& field, const std::vector<Point2>& endpoints,
                                    const Pose2& start) const {
  ScanMatchResult result;
  result.pose = result.search_pose = start;
  result.endpoints = endpoints.size();
  if (endpoints.size() < options_.min_endpoints || field.empty()) return result;

  const LikelihoodField::Lattice lattice = field.distance_lattice();
  const ceres::Grid2D<float, 1> grid(lattice.values, 0, lattice.rows, 0, lattice.cols);
  const EndpointDistances::Interpolator interpolator(grid);
  const double inv_cell = 1.0 / lattice.meters_per_cell;
  auto* functor =
      new EndpointDistances{&interpolator, &endpoints, inv_cell, -lattice.origin.x * inv_cell + lattice.offset,
                            -lattice.origin.y * inv_cell + lattice.offset};
  const int n = static_cast<int>(endpoints.size());
  double pose[3] = {start.x, start.y, start.theta};
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EndpointDistances, ceres::DYNAMIC, 3>(functor, n), nullptr,
                           pose);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options_.max_refine_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, &jacobian);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, 3);
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int k = jacobian.rows[static_cast<std::size_t>(row)]; k < jacobian.rows[static_cast<std::size_t>(row) + 1];
         ++k) {
      j(row, jacobian.cols[static_cast<std::size_t>(k)]) = jacobian.values[static_cast<std::size_t>(k)];
    }
  }
  double sum_sq = 0.0;
  for (double r : residuals) {
    sum_sq += r * r;
    result.inliers += std::abs(r) <= options_.inlier_distance_m;
  }
  result.pose = Pose2{pose[0], pose[1], pose[2]}.wrapped();
  result.rms_distance_m = std::sqrt(sum_sq / n);

  // Gauss-Newton covariance s^2 (J^T J)^-1, inflated and floored (see the header).
  const Eigen::Matrix3d information = j.transpose() * j;
  const double variance = std::max(sum_sq / std::max(n - 3, 1), options_.min_xy_std_m * options_.min_xy_std_m);
  const Eigen::Matrix3d regularised = information + 1e-9 * Eigen::Matrix3d::Identity();
  result.covariance = options_.correlation_inflation * variance * regularised.inverse();
  result.covariance(0, 0) += options_.min_xy_std_m * options_.min_xy_std_m;
  result.covariance(1, 1) += options_.min_xy_std_m * options_.min_xy_std_m;
  result.covariance(2, 2) += options_.min_theta_std_rad * options_.min_theta_std_rad;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> translational(information.topLeftCorner<2, 2>() / n);
  const double largest = translational.eigenvalues()(1), smallest = translational.eigenvalues()(0);
  result.degenerate = !(largest > 0.0) || smallest < options_.degenerate_eigen_ratio * largest;
  result.weak_direction = {translational.eigenvectors()(0, 0), translational.eigenvectors()(1, 0)};
  result.usable =
      result.endpoints >= options_.min_endpoints && result.inlier_fraction() >= options_.min_inlier_fraction;
  return result;
}

std::vector<Point2> endpoints_on_observed_cells(const OccupancyGrid& map, const std::vector<Point2>& endpoints,
                                                const Pose2& pose, int radius_cells, std::size_t min_kept) {
  std::vector<Point2> kept;
  kept.reserve(endpoints.size());
  for (const Point2& p : endpoints) {
    const CellIndex c = map.world_to_cell(pose.transform(p));
    bool observed = false;
    for (int dy = -radius_cells; dy <= radius_cells && !observed; ++dy) {
      for (int dx = -radius_cells; dx <= radius_cells && !observed; ++dx)
        observed = map.log_odds({c.x + dx, c.y + dy}) != 0;
    }
    if (observed) kept.push_back(p);
  }
  return kept.size() < min_kept ? endpoints : kept;
}

}  // namespace botlab::slam
