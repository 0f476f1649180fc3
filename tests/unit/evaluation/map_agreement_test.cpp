#include "botlab/evaluation/map_agreement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace botlab::evaluation {
namespace {

TEST(MapAgreement, CountsSignsOfCellsKnownInBoth) {
  OccupancyGrid a(4, 1, 1.0), b(4, 1, 1.0);
  a.mutable_cells() = {10, -5, 3, 0};
  b.mutable_cells() = {1, -1, -7, 4};
  const MapAgreement m = compare_maps(a, b);
  EXPECT_EQ(m.known_in_both, 3u);
  EXPECT_EQ(m.occupied_in_both, 1u);
  EXPECT_EQ(m.free_in_both, 1u);
  EXPECT_EQ(m.a_occupied_b_free, 1u);
  EXPECT_EQ(m.known_only_in_b, 1u);
  EXPECT_NEAR(m.agreement(), 2.0 / 3.0, 1e-12);
}

TEST(MapAgreement, ComparesByWorldPositionAcrossPlacements) {
  OccupancyGrid a(2, 2, 1.0, {0.0, 0.0}), b(4, 4, 1.0, {-1.0, -1.0});
  a.set_log_odds({1, 1}, 5);
  b.set_log_odds({2, 2}, 9);
  const MapAgreement m = compare_maps(a, b);
  EXPECT_EQ(m.occupied_in_both, 1u);
  EXPECT_EQ(m.known_in_both, 1u);
}

// A room's walls, and the same map moved by a known rigid motion.
OccupancyGrid room_map(const Pose2& moved) {
  OccupancyGrid g(120, 120, 0.05, {-3.0, -3.0});
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const Point2 p = moved.inverse().transform(g.cell_center({x, y}));
      const double edge = std::max(std::abs(p.x + 0.3 * p.y), std::abs(p.y));
      if (edge < 1.8) g.set_log_odds({x, y}, edge > 1.7 ? 100 : -100);
    }
  }
  return g;
}

TEST(MapAgreement, AlignmentFindsTheRigidMotionBetweenMaps) {
  const Pose2 moved{0.06, -0.035, 0.02};
  const OccupancyGrid a = room_map({}), b = room_map(moved);
  const AlignedAgreement m = align_maps(a, b);
  EXPECT_LT(m.unaligned.agreement(), m.agreement.agreement() - 0.03);
  EXPECT_GT(m.agreement.agreement(), 0.99);
  EXPECT_NEAR(m.a_to_b.x, moved.x, 0.01);
  EXPECT_NEAR(m.a_to_b.y, moved.y, 0.01);
  EXPECT_NEAR(m.a_to_b.theta, moved.theta, 0.004);
  MapAlignmentOptions bad;
  bad.shift_step_m = 0.0;
  EXPECT_THROW(align_maps(a, b, bad), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::evaluation
