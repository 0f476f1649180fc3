#include "botlab/explore/frontier_tour.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace botlab::explore {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void check_constraints(const TourCosts& costs, const TourConstraints& c) {
  const std::size_t n = costs.size();
  if (c.fixed_first >= n && n > 0) throw std::invalid_argument("TourConstraints: fixed_first is not a node");
  if (c.fixed_end && c.fixed_first != 0 && c.fixed_first == n - 1) {
    throw std::invalid_argument("TourConstraints: fixed_first cannot be the fixed end");
  }
}

// The nodes every tour holds in place: 0, fixed_first, and the end; and how many lead it.
std::vector<std::size_t> fixed_skeleton(const TourCosts& costs, const TourConstraints& c, std::size_t& prefix) {
  const std::size_t n = costs.size();
  std::vector<std::size_t> tour{0};
  if (c.fixed_first != 0) tour.push_back(c.fixed_first);
  prefix = tour.size();
  if (c.fixed_end && n > 1 && tour.back() != n - 1) tour.push_back(n - 1);
  return tour;
}

}  // namespace

double tour_length(const TourCosts& costs, const std::vector<std::size_t>& tour) {
  double total = 0.0;
  for (std::size_t k = 1; k < tour.size(); ++k) total += costs(tour[k - 1], tour[k]);
  return total;
}

void two_opt(const TourCosts& costs, std::vector<std::size_t>& tour, std::size_t fixed_prefix, bool fixed_end) {
  const std::size_t m = tour.size();
  if (m < 3) return;
  // Reversible positions: [lo, hi]. Reversing tour[i..j] replaces legs (i-1, i) and (j, j+1) by
  // (i-1, j) and (i, j+1); at an open end j + 1 does not exist and only one leg changes.
  const std::size_t lo = std::max<std::size_t>(fixed_prefix, 1);
  const std::size_t hi = fixed_end ? m - 2 : m - 1;
  bool improved = true;
  while (improved) {
    improved = false;
    for (std::size_t i = lo; i < hi; ++i) {
      for (std::size_t j = i + 1; j <= hi; ++j) {
        const std::size_t a = tour[i - 1];
        const std::size_t b = tour[i];
        const std::size_t c = tour[j];
        double before = costs(a, b);
        double after = costs(a, c);
        if (j + 1 < m) {
          const std::size_t d = tour[j + 1];
          before += costs(c, d);
          after += costs(b, d);
        }
        // A relative margin, so rounding cannot make two reversals undo each other forever.
        if (after < before - 1e-9 * (1.0 + before)) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i),
                       tour.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          improved = true;
        }
      }
    }
  }
}

std::vector<std::size_t> plan_tour(const TourCosts& costs, const TourConstraints& constraints) {
  const std::size_t n = costs.size();
  if (n == 0) return {};
  check_constraints(costs, constraints);
  std::size_t prefix = 0;
  std::vector<std::size_t> tour = fixed_skeleton(costs, constraints, prefix);
  const bool closed_end = constraints.fixed_end && n > 1;
  std::vector<char> placed(n, 0);
  for (const std::size_t v : tour) placed[v] = 1;
  // Cheapest insertion: positions p in [prefix, size] insert before tour[p]; p == size appends
  // (an open end only).
  for (;;) {
    double best_cost = kInfinity;
    std::size_t best_node = n;
    std::size_t best_pos = 0;
    const std::size_t last_pos = closed_end ? tour.size() - 1 : tour.size();
    for (std::size_t v = 0; v < n; ++v) {
      if (placed[v]) continue;
      for (std::size_t p = prefix; p <= last_pos; ++p) {
        const std::size_t before = tour[p - 1];
        const double added =
            p < tour.size() ? costs(before, v) + costs(v, tour[p]) - costs(before, tour[p]) : costs(before, v);
        if (added < best_cost) {
          best_cost = added;
          best_node = v;
          best_pos = p;
        }
      }
    }
    if (best_node == n) break;
    tour.insert(tour.begin() + static_cast<std::ptrdiff_t>(best_pos), best_node);
    placed[best_node] = 1;
  }
  two_opt(costs, tour, prefix, closed_end);
  return tour;
}

std::vector<std::size_t> optimal_tour(const TourCosts& costs, const TourConstraints& constraints) {
  const std::size_t n = costs.size();
  if (n == 0) return {};
  if (n > 10) throw std::invalid_argument("optimal_tour: at most 10 nodes");
  check_constraints(costs, constraints);
  std::size_t prefix = 0;
  const std::vector<std::size_t> skeleton = fixed_skeleton(costs, constraints, prefix);
  const bool closed_end = constraints.fixed_end && n > 1;
  std::vector<std::size_t> free_nodes;
  for (std::size_t v = 0; v < n; ++v) {
    if (std::find(skeleton.begin(), skeleton.end(), v) == skeleton.end()) free_nodes.push_back(v);
  }
  std::vector<std::size_t> best;
  double best_length = kInfinity;
  do {
    std::vector<std::size_t> tour(skeleton.begin(), skeleton.begin() + static_cast<std::ptrdiff_t>(prefix));
    tour.insert(tour.end(), free_nodes.begin(), free_nodes.end());
    if (closed_end && skeleton.size() > prefix) tour.push_back(skeleton.back());
    const double length = tour_length(costs, tour);
    if (length < best_length) {
      best_length = length;
      best = tour;
    }
  } while (std::next_permutation(free_nodes.begin(), free_nodes.end()));
  return best;
}

}  // namespace botlab::explore
