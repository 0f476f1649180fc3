#include "botlab/slam/sensor_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace botlab::slam {
namespace {

// A 4 m x 4 m room at 5 cm, walls on its border cells.
OccupancyGrid room() {
  OccupancyGrid grid(80, 80, 0.05, {-2.0, -2.0});
  for (int i = 0; i < 80; ++i) {
    for (CellIndex c : {CellIndex{i, 0}, CellIndex{i, 79}, CellIndex{0, i}, CellIndex{79, i}}) grid.set_log_odds(c, 50);
  }
  return grid;
}

// Endpoints (robot frame) of a robot at `pose` seeing the room's walls, one per degree.
std::vector<Point2> room_endpoints(const Pose2& pose) {
  std::vector<Point2> out;
  const double wall = 2.0 - 0.025;  // centre line of the border cells
  const Pose2 inv = pose.inverse();
  for (int k = 0; k < 360; ++k) {
    const double a = k * kPi / 180.0;
    const double c = std::cos(a), s = std::sin(a);
    double t = 1e9;
    if (c > 1e-9) t = std::min(t, (wall - pose.x) / c);
    if (c < -1e-9) t = std::min(t, (-wall - pose.x) / c);
    if (s > 1e-9) t = std::min(t, (wall - pose.y) / s);
    if (s < -1e-9) t = std::min(t, (-wall - pose.y) / s);
    out.push_back(inv.transform({pose.x + t * c, pose.y + t * s}));
  }
  return out;
}

TEST(LikelihoodField, DistanceIsZeroOnWallsAndClippedFarAway) {
  SensorModelOptions o;
  o.max_distance_m = 0.5;
  LikelihoodField field(o);
  field.rebuild(room());
  EXPECT_DOUBLE_EQ(field.distance_at({-1.99, 0.0}), 0.0);
  EXPECT_NEAR(field.distance_at({-1.99 + 0.2, 0.0}), 0.2, 1e-6);
  EXPECT_DOUBLE_EQ(field.distance_at({0.0, 0.0}), 0.5);
  EXPECT_DOUBLE_EQ(field.log_likelihood_at({30.0, 0.0}), field.far_log_likelihood());
  // Likelihood falls with distance from the wall, to the far value.
  const double on_wall = field.log_likelihood_at({-1.975, 0.0});
  const double near_wall = field.log_likelihood_at({-1.875, 0.0});
  EXPECT_GT(on_wall, near_wall);
  EXPECT_GT(near_wall, field.far_log_likelihood());
  EXPECT_NEAR(field.log_likelihood_at({0.0, 0.0}), field.far_log_likelihood(), 1e-6);
}

TEST(LikelihoodField, EmptyMapIsFarEverywhere) {
  LikelihoodField field;
  field.rebuild(OccupancyGrid(10, 10, 0.05));
  EXPECT_NEAR(field.log_likelihood_at({0.1, 0.1}), field.far_log_likelihood(), 1e-6);
}

TEST(SensorModel, TruePoseScoresHighestAmongOffsets) {
  const SensorModel model;
  LikelihoodField field(model.options());
  field.rebuild(room());
  const Pose2 truth{0.3, -0.4, 0.5};
  const auto endpoints = room_endpoints(truth);
  const double best = model.log_weight(field, endpoints, truth);
  for (const Pose2& off :
       {Pose2{0.35, -0.4, 0.5}, Pose2{0.3, -0.3, 0.5}, Pose2{0.3, -0.4, 0.55}, Pose2{0.1, -0.4, 0.5}}) {
    EXPECT_GT(best, model.log_weight(field, endpoints, off)) << off.x << " " << off.y << " " << off.theta;
  }
}

TEST(SensorModel, RayStrideSubsamplesHits) {
  SensorModelOptions o;
  o.ray_stride = 3;
  const SensorModel model(o);
  ProjectedScan scan;
  for (int i = 0; i < 10; ++i) scan.rays.push_back({{0, 0}, {static_cast<double>(i), 0}, i != 4});
  const auto ends = model.select_endpoints(scan);
  ASSERT_EQ(ends.size(), 3u);  // hits 0 1 2 3 5 6 7 8 9 -> every third: 0, 3, 7
  EXPECT_EQ(ends[1].x, 3.0);
  EXPECT_EQ(ends[2].x, 7.0);
}

// A wall cell at x in [0.5, 0.55) seen from the left (free cells before it, unknown behind it),
// 5 cm cells: its observed face is x = 0.5.
OccupancyGrid wall_seen_from_the_left() {
  OccupancyGrid grid(40, 20, 0.05, {0.0, -0.5});
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 10; ++x) grid.set_log_odds({x, y}, -20);
    grid.set_log_odds({10, y}, 20);
  }
  return grid;
}

TEST(LikelihoodField, ObservedFacesFieldIsZeroOnTheFaceAndGrowsOnBothSides) {
  SensorModelOptions o;
  o.field = LikelihoodFieldKind::kObservedFaces;
  LikelihoodField field(o);
  field.rebuild(wall_seen_from_the_left());
  EXPECT_NEAR(field.interpolated_distance_m({0.5, 0.013}), 0.0, 1e-6);
  EXPECT_NEAR(field.interpolated_distance_m({0.48, 0.013}), 0.02, 1e-6);  // in front
  EXPECT_NEAR(field.interpolated_distance_m({0.52, 0.013}), 0.02, 1e-6);  // inside the wall
  // The unseen back face (x = 0.55, unknown beyond) is no surface: behind the wall the distance
  // keeps growing from the observed face.
  EXPECT_NEAR(field.interpolated_distance_m({0.55, 0.013}), 0.05, 1e-6);
  EXPECT_NEAR(field.interpolated_distance_m({0.6, 0.013}), 0.1, 1e-6);
  // So an endpoint scores best on the face, where a range to a grid wall ends.
  const double on_face = field.log_likelihood_at({0.5, 0.0});
  for (const double x : {0.475, 0.49, 0.51, 0.525, 0.545}) EXPECT_GT(on_face, field.log_likelihood_at({x, 0.0})) << x;
  // The clearance stays centre to centre.
  EXPECT_NEAR(field.distance_at({0.325, 0.0}), 0.2, 1e-6);
}

// What the observed-faces field is for: the centre field scores an endpoint on the face worse
// than one half a cell inside the wall, at the wall cell's centre, which pulls a grid world's
// SLAM estimate half a cell off (README "Simulated runs").
TEST(LikelihoodField, CentreFieldPrefersTheWallCellsCentreToItsFace) {
  LikelihoodField field;
  field.rebuild(wall_seen_from_the_left());
  EXPECT_GT(field.log_likelihood_at({0.525, 0.0}), field.log_likelihood_at({0.5, 0.0}));
  EXPECT_NEAR(field.interpolated_distance_m({0.5, 0.0}), 0.025, 1e-6);
}

TEST(SensorModel, RejectsBadOptions) {
  SensorModelOptions o;
  o.sigma_hit_m = 0.0;
  EXPECT_THROW(SensorModel{o}, std::invalid_argument);
  o = {};
  o.ray_stride = 0;
  EXPECT_THROW(SensorModel{o}, std::invalid_argument);
}

}  // namespace
}  // namespace botlab::slam
