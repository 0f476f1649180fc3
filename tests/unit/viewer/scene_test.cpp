// Scene state: traces, boxes of what is known.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/viewer/scene.hpp"

namespace botlab::viewer {
namespace {

TEST(PoseTrack, TraceKeepsPointsAtLeastTheSpacingApart) {
  PoseTrack track;
  TraceOptions o;
  o.min_spacing_m = 0.125;
  for (int i = 0; i <= 32; ++i) track.add({i, {i / 32.0, 0.0, 0.0}}, o);  // 1 m in exact 1/32 m steps
  EXPECT_EQ(track.poses_received, 33u);
  ASSERT_EQ(track.trace.size(), 9u);  // 0, 0.125, ..., 1
  for (std::size_t i = 1; i < track.trace.size(); ++i) EXPECT_DOUBLE_EQ(track.trace[i].x - track.trace[i - 1].x, 0.125);
  EXPECT_NEAR(track.latest->pose.x, 1.0, 1e-12);
}

TEST(PoseTrack, ThinningKeepsTheWholeExtentWithinTheLimit) {
  PoseTrack track;
  TraceOptions o;
  o.min_spacing_m = 0.0;
  o.max_points = 100;
  for (int i = 0; i < 1000; ++i) track.add({i, {static_cast<double>(i), 0.0, 0.0}}, o);
  EXPECT_LE(track.trace.size(), 100u);
  EXPECT_DOUBLE_EQ(track.trace.front().x, 0.0);
  EXPECT_DOUBLE_EQ(track.trace.back().x, 999.0);
  for (std::size_t i = 1; i < track.trace.size(); ++i) EXPECT_GT(track.trace[i].x, track.trace[i - 1].x);
}

TEST(PoseTrack, NonFinitePosesAreIgnored) {
  PoseTrack track;
  EXPECT_FALSE(track.add({0, {std::nan(""), 0.0, 0.0}}, {}));
  EXPECT_FALSE(track.latest.has_value());
  EXPECT_TRUE(track.trace.empty());
}

TEST(SceneBoxes, KnownCellsBoxCoversExactlyTheKnownCells) {
  OccupancyGrid map(20, 10, 0.1, {-1.0, -0.5});
  EXPECT_TRUE(known_cells_box(map).empty);
  map.set_log_odds({3, 2}, -50);
  map.set_log_odds({7, 6}, 90);
  const WorldBox b = known_cells_box(map);
  EXPECT_NEAR(b.min_x, -1.0 + 0.3, 1e-12);
  EXPECT_NEAR(b.max_x, -1.0 + 0.8, 1e-12);
  EXPECT_NEAR(b.min_y, -0.5 + 0.2, 1e-12);
  EXPECT_NEAR(b.max_y, -0.5 + 0.7, 1e-12);
}

TEST(SceneBoxes, ContentBoxJoinsMapTracesParticlesAndPath) {
  Scene s;
  EXPECT_TRUE(content_box(s).empty);
  s.map = OccupancyGrid(10, 10, 0.1, {0.0, 0.0});  // all unknown: the whole map, as nothing else is known
  WorldBox only_map = content_box(s);
  EXPECT_NEAR(only_map.max_x, 1.0, 1e-12);
  s.pose(PoseSource::kTruth).add({0, {-2.0, 0.5, 0.0}}, {});
  s.particles = std::vector<Particle>{{{3.0, 0.2, 0.0}, 1.0}};
  s.path = std::vector<Pose2>{{0.0, -4.0, 0.0}};
  const WorldBox b = content_box(s);
  EXPECT_DOUBLE_EQ(b.min_x, -2.0);
  EXPECT_DOUBLE_EQ(b.max_x, 3.0);
  EXPECT_DOUBLE_EQ(b.min_y, -4.0);
  EXPECT_DOUBLE_EQ(b.max_y, 0.5);
}

TEST(Scene, BestPosePrefersSlamThenTruthThenOdometry) {
  Scene s;
  EXPECT_FALSE(s.best_pose());
  s.pose(PoseSource::kOdometry).add({1, {1, 0, 0}}, {});
  EXPECT_DOUBLE_EQ(s.best_pose()->pose.x, 1.0);
  s.pose(PoseSource::kTruth).add({1, {2, 0, 0}}, {});
  EXPECT_DOUBLE_EQ(s.best_pose()->pose.x, 2.0);
  s.pose(PoseSource::kSlam).add({1, {3, 0, 0}}, {});
  EXPECT_DOUBLE_EQ(s.best_pose()->pose.x, 3.0);
}

TEST(Scene, ExplorationNames) {
  EXPECT_EQ(exploration_state_name(0), "INITIALIZING");
  EXPECT_EQ(exploration_state_name(3), "COMPLETED_EXPLORATION");
  EXPECT_EQ(exploration_state_name(9), "state 9");
  EXPECT_EQ(exploration_status_name(2), "failed");
  EXPECT_EQ(exploration_status_name(-1), "status -1");
}

}  // namespace
}  // namespace botlab::viewer
