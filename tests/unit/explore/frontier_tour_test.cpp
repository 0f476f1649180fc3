// The frontier tour's heuristic (frontier_tour.hpp): 2-opt never lengthens a tour, the heuristic
// solves small known instances optimally, tours hold every node once and keep their fixed nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "botlab/explore/frontier_tour.hpp"

namespace botlab::explore {
namespace {

struct Xy {
  double x, y;
};

TourCosts euclidean(const std::vector<Xy>& p) {
  TourCosts c(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) c.set(i, j, std::hypot(p[i].x - p[j].x, p[i].y - p[j].y));
  }
  return c;
}

std::vector<Xy> random_points(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0.0, 20.0);
  std::vector<Xy> p;
  for (std::size_t i = 0; i < n; ++i) p.push_back({u(rng), u(rng)});
  return p;
}

bool is_permutation_of_all(const std::vector<std::size_t>& tour, std::size_t n) {
  std::vector<std::size_t> sorted = tour;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (sorted.size() != n || sorted[i] != i) return false;
  }
  return true;
}

TEST(FrontierTour, TwoOptNeverLengthensATour) {
  std::mt19937_64 rng(16);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 25);
    const TourCosts costs = euclidean(random_points(rng, n));
    std::vector<std::size_t> tour(n);
    for (std::size_t i = 0; i < n; ++i) tour[i] = i;
    std::shuffle(tour.begin() + 1, tour.end(), rng);
    const bool fixed_end = trial % 2 == 1;
    const std::size_t prefix = 1 + static_cast<std::size_t>(trial % 3 == 2);
    const std::vector<std::size_t> before = tour;
    two_opt(costs, tour, prefix, fixed_end);
    EXPECT_LE(tour_length(costs, tour), tour_length(costs, before) + 1e-9) << "trial " << trial;
    EXPECT_TRUE(is_permutation_of_all(tour, n));
    for (std::size_t k = 0; k < prefix && k < n; ++k) EXPECT_EQ(tour[k], before[k]);
    if (fixed_end) {
      EXPECT_EQ(tour.back(), before.back());
    }
  }
}

TEST(FrontierTour, SolvesPointsOnALineOptimally) {
  // The robot in a corridor, frontiers on both sides: nearest-first zig-zags (-1, 1.5, -2.5, 3,
  // -4: 1 + 2.5 + 4 + 5.5 + 7 = 20 m); the shortest tour finishes the shorter side first.
  const std::vector<Xy> p = {{0, 0}, {-1, 0}, {1.5, 0}, {-2.5, 0}, {3, 0}, {-4, 0}};
  const TourCosts costs = euclidean(p);
  const std::vector<std::size_t> tour = plan_tour(costs);
  const std::vector<std::size_t> best = optimal_tour(costs);
  EXPECT_NEAR(tour_length(costs, tour), tour_length(costs, best), 1e-9);
  // Right end (3 m) first, then the left end (7 m more): 10 m.
  EXPECT_NEAR(tour_length(costs, best), 10.0, 1e-9);
}

TEST(FrontierTour, SolvesACircleAroundTheRobotOptimally) {
  // Eight frontiers on a circle of radius 5 around a robot at its centre, ending at home (the
  // centre): the optimal tour goes round the circle.
  std::vector<Xy> p = {{0, 0}};
  for (int k = 0; k < 7; ++k) p.push_back({5 * std::cos(k * 2 * M_PI / 7), 5 * std::sin(k * 2 * M_PI / 7)});
  p.push_back({0, 0});  // home
  const TourCosts costs = euclidean(p);
  TourConstraints home;
  home.fixed_end = true;
  const std::vector<std::size_t> tour = plan_tour(costs, home);
  ASSERT_EQ(tour.size(), p.size());
  EXPECT_EQ(tour.front(), 0u);
  EXPECT_EQ(tour.back(), p.size() - 1);
  const double chord = 2 * 5 * std::sin(M_PI / 7);
  EXPECT_NEAR(tour_length(costs, tour), 5 + 6 * chord + 5, 1e-9);
  EXPECT_NEAR(tour_length(costs, tour), tour_length(costs, optimal_tour(costs, home)), 1e-9);
}

TEST(FrontierTour, MatchesTheOptimumOnMostSmallRandomInstancesAndIsNeverFarOff) {
  std::mt19937_64 rng(7);
  int optimal = 0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    const TourCosts costs = euclidean(random_points(rng, 7));
    TourConstraints c;
    c.fixed_end = trial % 2 == 0;
    const double heuristic = tour_length(costs, plan_tour(costs, c));
    const double best = tour_length(costs, optimal_tour(costs, c));
    EXPECT_GE(heuristic, best - 1e-9);
    EXPECT_LE(heuristic, 1.25 * best) << "trial " << trial;
    if (heuristic <= best + 1e-9) ++optimal;
  }
  EXPECT_GE(optimal, 80);
}

TEST(FrontierTour, KeepsTheFixedFirstNodeAndEnd) {
  std::mt19937_64 rng(3);
  const TourCosts costs = euclidean(random_points(rng, 9));
  TourConstraints c;
  c.fixed_first = 5;
  c.fixed_end = true;
  const std::vector<std::size_t> tour = plan_tour(costs, c);
  ASSERT_EQ(tour.size(), 9u);
  EXPECT_EQ(tour[0], 0u);
  EXPECT_EQ(tour[1], 5u);
  EXPECT_EQ(tour.back(), 8u);
  EXPECT_TRUE(is_permutation_of_all(tour, 9));
  EXPECT_NEAR(tour_length(costs, tour), tour_length(costs, optimal_tour(costs, c)), 0.25 * tour_length(costs, tour));
  TourConstraints bad;
  bad.fixed_first = 9;
  EXPECT_THROW(plan_tour(costs, bad), std::invalid_argument);
}

TEST(FrontierTour, TinyInstances) {
  EXPECT_TRUE(plan_tour(TourCosts(0)).empty());
  EXPECT_EQ(plan_tour(TourCosts(1)), std::vector<std::size_t>{0});
  TourConstraints home;
  home.fixed_end = true;
  EXPECT_EQ(plan_tour(TourCosts(2), home), (std::vector<std::size_t>{0, 1}));
}

}  // namespace
}  // namespace botlab::explore
