#pragma once
// The order of the frontiers as a short tour (issue 16): instead of always the nearest frontier
// (which leaves small ones behind and crosses the building for them later), the robot drives the
// first leg of a short open tour that starts at the robot, visits every frontier target once and
// ends at home. A travelling-salesman heuristic on a symmetric cost matrix:
//   - cheapest insertion (D. J. Rosenkrantz, R. E. Stearns and P. M. Lewis, "An Analysis of Several
//     Heuristics for the Traveling Salesman Problem", SIAM J. Computing 6, 1977): start from the
//     fixed nodes and repeatedly insert the node whose cheapest insertion adds the least cost;
//   - then 2-opt (G. A. Croes, "A Method for Solving Traveling-Salesman Problems", Operations
//     Research 6, 1958): reverse a stretch of the tour while that shortens it, until no reversal
//     does. A reversal is applied only when it shortens the tour, so 2-opt never lengthens one.
// Deterministic: ties go to the lower node index and the earlier position.
#include <cstddef>
#include <vector>

namespace botlab::explore {

// A symmetric cost matrix over n nodes [m], row-major. Node 0 is where the tour starts (the robot).
class TourCosts {
 public:
  explicit TourCosts(std::size_t n) : n_(n), cost_(n * n, 0.0) {}
  std::size_t size() const { return n_; }
  double operator()(std::size_t i, std::size_t j) const { return cost_[i * n_ + j]; }
  void set(std::size_t i, std::size_t j, double c) {
    cost_[i * n_ + j] = c;
    cost_[j * n_ + i] = c;
  }

 private:
  std::size_t n_;
  std::vector<double> cost_;
};

struct TourConstraints {
  // The tour ends at the last node (n - 1), e.g. home; otherwise it ends anywhere (open).
  bool fixed_end = false;
  // The tour's second node (its first leg) is this node (e.g. the current target); 0: free.
  std::size_t fixed_first = 0;
};

// The length of an open tour (the sum of its legs).
double tour_length(const TourCosts& costs, const std::vector<std::size_t>& tour);

// Improves `tour` (starting at node 0; its first `fixed_prefix` nodes and, with fixed_end, its last
// node stay where they are) by 2-opt reversals until none shortens it. Never longer than before.
void two_opt(const TourCosts& costs, std::vector<std::size_t>& tour, std::size_t fixed_prefix, bool fixed_end);

// A short tour over all nodes: 0 first, then constraints.fixed_first (when set), ..., and n - 1
// last with fixed_end. Cheapest insertion, then 2-opt. Empty for an empty matrix.
std::vector<std::size_t> plan_tour(const TourCosts& costs, const TourConstraints& constraints = {});

// The shortest tour by trying every order (n! / ...; for tests and tiny instances, n <= 9).
std::vector<std::size_t> optimal_tour(const TourCosts& costs, const TourConstraints& constraints = {});

}  // namespace botlab::explore
