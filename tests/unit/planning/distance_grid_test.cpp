// Obstacle distance grid: exact against brute force, BotLab's obstacle rule, the radius tie rule.
#include "botlab/planning/distance_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "random_grids.hpp"

namespace botlab::planning {
namespace {

using test::random_grid;

// Squared distance [cells^2] from each cell to the nearest obstacle by checking every pair.
std::vector<int64_t> brute_force_squared(const OccupancyGrid& map, int obstacle_min_log_odds) {
  std::vector<int64_t> out(map.num_cells(), kNoObstacleSquaredCells);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      int64_t best = kNoObstacleSquaredCells;
      for (int oy = 0; oy < map.height(); ++oy) {
        for (int ox = 0; ox < map.width(); ++ox) {
          if (map.log_odds({ox, oy}) < obstacle_min_log_odds) continue;
          const int64_t d2 = int64_t{x - ox} * (x - ox) + int64_t{y - oy} * (y - oy);
          best = std::min(best, d2);
        }
      }
      out[static_cast<std::size_t>(y) * map.width() + x] = best;
    }
  }
  return out;
}

void expect_matches_brute_force(const OccupancyGrid& map, const DistanceGridOptions& options) {
  const DistanceGrid grid(map, options);
  const auto expected = brute_force_squared(map, options.obstacle_min_log_odds);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * map.width() + x;
      ASSERT_EQ(grid.squared_cells({x, y}), expected[i]) << "cell " << x << "," << y;
      const float want = expected[i] == kNoObstacleSquaredCells
                             ? std::numeric_limits<float>::infinity()
                             : static_cast<float>(std::sqrt(static_cast<double>(expected[i])) * map.meters_per_cell());
      ASSERT_EQ(grid.distance_m({x, y}), want) << "cell " << x << "," << y;
    }
  }
}

TEST(DistanceGrid, ExactOnRandomGrids) {
  const int sizes[][2] = {{1, 1}, {1, 17}, {23, 1}, {7, 5}, {31, 29}, {64, 40}};
  const double densities[] = {0.0, 0.01, 0.1, 0.5, 1.0};
  uint32_t seed = 1;
  for (const auto& s : sizes) {
    for (double p : densities) {
      SCOPED_TRACE(::testing::Message() << s[0] << "x" << s[1] << " p=" << p);
      expect_matches_brute_force(random_grid(s[0], s[1], p, 0.05, seed++), {});
      expect_matches_brute_force(random_grid(s[0], s[1], p, 0.05, seed++), {1});
    }
  }
}

TEST(DistanceGrid, ZeroOnObstaclesAndUnknownIsAnObstacleByDefault) {
  OccupancyGrid map = test::free_grid(9, 9);
  map.set_log_odds({2, 2}, 1);   // occupied
  map.set_log_odds({6, 6}, 0);   // unknown
  map.set_log_odds({6, 2}, -1);  // free, barely
  const DistanceGrid grid(map);
  EXPECT_EQ(grid.distance_m({2, 2}), 0.0f);
  EXPECT_EQ(grid.distance_m({6, 6}), 0.0f);
  EXPECT_TRUE(grid.is_obstacle({6, 6}));
  EXPECT_FALSE(grid.is_obstacle({6, 2}));
  EXPECT_EQ(grid.squared_cells({6, 2}), 16);  // 4 cells from both obstacles
  EXPECT_FLOAT_EQ(grid.distance_m({6, 2}), 0.2f);

  const DistanceGrid unknown_free(map, {1});
  EXPECT_FALSE(unknown_free.is_obstacle({6, 6}));
  EXPECT_EQ(unknown_free.squared_cells({6, 6}), 32);
}

TEST(DistanceGrid, NoObstacleIsInfinite) {
  const DistanceGrid grid(test::free_grid(5, 4));
  EXPECT_EQ(grid.squared_cells({2, 2}), kNoObstacleSquaredCells);
  EXPECT_TRUE(std::isinf(grid.distance_m({2, 2})));
  EXPECT_TRUE(grid.is_clear({2, 2}, 1000.0));
  EXPECT_FALSE(grid.is_clear({5, 2}, 0.0));  // outside the map
}

TEST(DistanceGrid, MapEdgeIsNotAnObstacle) {
  OccupancyGrid map = test::free_grid(10, 1);
  map.set_log_odds({9, 0}, 100);
  const DistanceGrid grid(map);
  EXPECT_EQ(grid.squared_cells({0, 0}), 81);
}

TEST(DistanceGrid, UpdateReusesAndResizes) {
  DistanceGrid grid(random_grid(20, 10, 0.2, 0.0, 7));
  const OccupancyGrid other = random_grid(13, 27, 0.1, 0.1, 8, 0.1, {3.0, 4.0});
  grid.update(other);
  EXPECT_EQ(grid.width(), 13);
  EXPECT_EQ(grid.height(), 27);
  EXPECT_EQ(grid.meters_per_cell(), 0.1);
  EXPECT_EQ(grid.all_squared_cells(), DistanceGrid(other).all_squared_cells());
}

TEST(DistanceGrid, RejectsBadThreshold) {
  const OccupancyGrid map = test::free_grid(2, 2);
  EXPECT_THROW(DistanceGrid(map, {-128}), std::invalid_argument);
  EXPECT_THROW(DistanceGrid(map, {129}), std::invalid_argument);
  EXPECT_NO_THROW(DistanceGrid(map, {128}));
}

TEST(MaxBlockedSquaredCells, TiesAreBlockedWithDecimalInputs) {
  EXPECT_EQ(max_blocked_squared_cells(0.1, 0.05), 4);  // exactly 2 cells is not clear
  EXPECT_EQ(max_blocked_squared_cells(0.0, 0.05), 0);  // only obstacles
  EXPECT_EQ(max_blocked_squared_cells(0.15, 0.05), 9);
  EXPECT_EQ(max_blocked_squared_cells(0.3, 0.1), 9);    // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(max_blocked_squared_cells(0.07, 0.05), 1);  // sqrt(2) cells = 0.0707 m is clear
  EXPECT_THROW(max_blocked_squared_cells(-0.1, 0.05), std::invalid_argument);
  EXPECT_THROW(max_blocked_squared_cells(std::nan(""), 0.05), std::invalid_argument);
  EXPECT_THROW(max_blocked_squared_cells(0.1, 0.0), std::invalid_argument);
}

// Which OpenCV mode is exact: DIST_MASK_PRECISE (Felzenszwalb & Huttenlocher) agrees with the
// brute force to float precision; the 5x5 chamfer mask (Borgefors) does not.
TEST(DistanceGrid, OpenCvPreciseIsExactAndMask5IsNot) {
  const OccupancyGrid map = random_grid(60, 45, 0.02, 0.0, 99);
  const DistanceGrid grid(map);
  cv::Mat free_mask(map.height(), map.width(), CV_8U);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      free_mask.at<uint8_t>(y, x) = grid.is_obstacle({x, y}) ? 0 : 255;
    }
  }
  cv::Mat precise, mask5;
  cv::distanceTransform(free_mask, precise, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(free_mask, mask5, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  double worst_precise = 0.0, worst_mask5 = 0.0;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const double exact = std::sqrt(static_cast<double>(grid.squared_cells({x, y})));
      worst_precise = std::max(worst_precise, std::fabs(precise.at<float>(y, x) - exact));
      worst_mask5 = std::max(worst_mask5, std::fabs(mask5.at<float>(y, x) - exact));
    }
  }
  EXPECT_LT(worst_precise, 1e-4);
  EXPECT_GT(worst_mask5, 1e-2);
}

}  // namespace
}  // namespace botlab::planning
