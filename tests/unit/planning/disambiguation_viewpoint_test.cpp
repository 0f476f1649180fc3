// Where to drive to tell look-alike places apart (disambiguation_viewpoint.hpp): two rooms that
// look alike from inside get a viewpoint where their expected scans differ, reachable and clear
// at both places; a world symmetric under a half turn gives none; expected ranges and options.
#include "botlab/planning/disambiguation_viewpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "botlab/planning/clearance.hpp"

namespace botlab::planning {
namespace {

constexpr double kCell = 0.05;

// A free width_m x height_m world (origin at (0, 0)) with a wall round its edge.
OccupancyGrid free_world(double width_m, double height_m) {
  OccupancyGrid map(static_cast<int>(std::lround(width_m / kCell)), static_cast<int>(std::lround(height_m / kCell)),
                    kCell);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const bool edge = x < 2 || y < 2 || x >= map.width() - 2 || y >= map.height() - 2;
      map.set_log_odds({x, y}, edge ? CellOdds{100} : CellOdds{-100});
    }
  }
  return map;
}

// Marks the cells whose centres lie in [x0, x1] x [y0, y1] occupied.
void fill(OccupancyGrid& map, double x0, double y0, double x1, double y1) {
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const Point2 c = map.cell_center({x, y});
      if (c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1) map.set_log_odds({x, y}, CellOdds{100});
    }
  }
}

// A 1.5 m room with its lower-left interior corner at (x, y) and a 0.6 m door at the top of
// its east wall.
void room(OccupancyGrid& map, double x, double y) {
  fill(map, x - 0.1, y - 0.1, x + 1.6, y);        // south
  fill(map, x - 0.1, y + 1.5, x + 1.6, y + 1.6);  // north
  fill(map, x - 0.1, y - 0.1, x, y + 1.6);        // west
  fill(map, x + 1.5, y - 0.1, x + 1.6, y + 0.9);  // east, below the door
}

// Two identical rooms one above the other; outside the lower room's door stands a box.
OccupancyGrid two_rooms() {
  OccupancyGrid map = free_world(6.0, 6.5);
  room(map, 1.0, 1.0);
  room(map, 1.0, 3.6);
  fill(map, 3.2, 1.9, 3.6, 2.3);
  return map;
}

std::vector<Point2> placed(const Pose2& place, const std::vector<Point2>& path_robot) {
  std::vector<Point2> out;
  for (const Point2& p : path_robot) {
    const Pose2 q = place.compose({p.x, p.y, 0.0});
    out.push_back({q.x, q.y});
  }
  return out;
}

TEST(DisambiguationViewpoint, LookAlikeRoomsGetAViewpointWhereTheirScansDiffer) {
  const OccupancyGrid map = two_rooms();
  const DistanceGrid grid(map);
  ViewpointOptions options;
  options.max_range_m = 1.2;  // from inside, the rooms look the same: the box is out of reach
  options.max_travel_m = 2.5;
  const std::vector<PlaceHypothesis> places{{{1.5, 1.5, 0.3}, 0.6}, {{1.5, 4.1, 0.3}, 0.4}};
  EXPECT_EQ(places_difference(map, places, Pose2{}, options), 0.0);

  const std::optional<Viewpoint> v = choose_viewpoint(map, grid, places, options);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->difference_here, 0.0);
  EXPECT_GE(v->difference, options.min_difference);
  EXPECT_GT(v->candidates, 0u);
  // The difference is what the places' expected scans there say, not a number of its own.
  EXPECT_DOUBLE_EQ(places_difference(map, places, v->motion, options), v->difference);
  const Pose2 at_a = places[0].pose.compose(v->motion);
  const Pose2 at_b = places[1].pose.compose(v->motion);
  EXPECT_GE(range_difference(expected_ranges(map, at_a, options.rays, options.max_range_m),
                             expected_ranges(map, at_b, options.rays, options.max_range_m), options.range_difference_m),
            options.min_difference);
  // The path starts at the robot, ends at the viewpoint, is driveable at both places and short.
  ASSERT_GE(v->path_robot.size(), 2u);
  EXPECT_NEAR(v->path_robot.front().x, 0.0, 1e-9);
  EXPECT_NEAR(v->path_robot.front().y, 0.0, 1e-9);
  EXPECT_NEAR(v->path_robot.back().x, v->motion.x, 1e-9);
  EXPECT_NEAR(v->path_robot.back().y, v->motion.y, 1e-9);
  EXPECT_LE(v->path_length_m, options.max_travel_m + 0.5);
  EXPECT_GE(std::hypot(v->motion.x, v->motion.y), options.min_travel_m);
  for (const PlaceHypothesis& p : places) {
    const std::vector<Point2> path = placed(p.pose, v->path_robot);
    EXPECT_TRUE(Clearance::for_endpoints(grid, options.robot_radius_m, path.front(), path.back()).path_is_clear(path));
  }
  // In the door or out of it (the east walls' inner face is at x = 2.5), at both places.
  EXPECT_GT(at_a.x, 2.45);
  EXPECT_GT(at_b.x, 2.45);
}

TEST(DisambiguationViewpoint, HalfTurnSymmetricWorldHasNoUsefulViewpoint) {
  // A 4 m x 3 m room with boxes placed symmetrically under a half turn about its centre (2, 1.5).
  OccupancyGrid map = free_world(4.0, 3.0);
  fill(map, 0.8, 0.6, 1.2, 1.0);
  fill(map, 2.8, 2.0, 3.2, 2.4);
  fill(map, 2.4, 0.4, 2.6, 1.0);
  fill(map, 1.4, 2.0, 1.6, 2.6);
  const DistanceGrid grid(map);
  const Pose2 a{1.0, 2.2, 0.4};
  const Pose2 twin{4.0 - a.x, 3.0 - a.y, a.theta + kPi};
  const std::vector<PlaceHypothesis> places{{a, 0.5}, {twin, 0.5}};
  ViewpointOptions options;
  EXPECT_LT(places_difference(map, places, Pose2{}, options), options.min_difference);
  EXPECT_FALSE(choose_viewpoint(map, grid, places, options).has_value());
  // The same room made asymmetric by one more box: now a viewpoint exists.
  fill(map, 3.2, 0.4, 3.6, 0.8);
  const DistanceGrid grid2(map);
  EXPECT_TRUE(choose_viewpoint(map, grid2, places, options).has_value());
}

TEST(DisambiguationViewpoint, OnePlaceNeedsNoViewpoint) {
  const OccupancyGrid map = two_rooms();
  const DistanceGrid grid(map);
  EXPECT_FALSE(choose_viewpoint(map, grid, {{{1.5, 1.5, 0.0}, 1.0}}).has_value());
  EXPECT_FALSE(choose_viewpoint(map, grid, {}).has_value());
  EXPECT_THROW(choose_viewpoint(map, grid, {{{1.5, 1.5, 0.0}, 0.0}, {{1.5, 4.1, 0.0}, 1.0}}), std::invalid_argument);
}

TEST(DisambiguationViewpoint, ExpectedRangesHitTheFirstWall) {
  const OccupancyGrid map = free_world(4.0, 3.0);
  const std::vector<double> r = expected_ranges(map, {1.0, 1.5, 0.0}, 4, 5.0);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r[0], 2.9, 0.05);  // east wall's inner face at x = 3.9
  EXPECT_NEAR(r[1], 1.4, 0.05);  // north: y = 2.9
  EXPECT_NEAR(r[2], 0.9, 0.05);  // west: x = 0.1
  EXPECT_NEAR(r[3], 1.4, 0.05);  // south: y = 0.1
  EXPECT_EQ(expected_ranges(map, {1.0, 1.5, 0.0}, 4, 0.5), std::vector<double>(4, 0.5));
  EXPECT_DOUBLE_EQ(range_difference({1.0, 2.0, 3.0, 4.0}, {1.0, 2.5, 3.0, 4.1}, 0.3), 0.25);
  EXPECT_THROW(range_difference({1.0}, {1.0, 2.0}, 0.3), std::invalid_argument);
}

TEST(DisambiguationViewpoint, OptionsAreChecked) {
  ViewpointOptions o;
  EXPECT_NO_THROW(o.check());
  o.min_difference = 0.0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.min_travel_m = o.max_travel_m;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.rays = 2;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::planning
