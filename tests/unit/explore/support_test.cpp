// Map-frame odometry, coverage of a true world, the maze generator, and the committed mazes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ascii_grid.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/control/map_frame.hpp"
#include "botlab/explore/coverage.hpp"
#include "botlab/explore/maze.hpp"
#include "../../support/test_paths.hpp"

namespace botlab::explore {
namespace {

using test::ascii_grid;
using test::box_grid;
using test::fill_rect;

TEST(MapFrameCorrection, MovesOdometryIntoTheMapFrameWithTheCorrectionAtTheSlamPosesTime) {
  MapFrameCorrection frame(3.0);
  EXPECT_FALSE(frame.to_map({0, 0, 0}));
  // Odometry drives along its x axis at 1 m/s; the map frame is rotated by 90 degrees and
  // offset by (1, 2).
  for (int i = 0; i <= 20; ++i) frame.add_odometry({i * 100000, {0.1 * i, 0.0, 0.0}});
  const Pose2 map_from_odom{1.0, 2.0, kPi / 2};
  // A SLAM pose for t = 0.55 s (between odometry samples), arriving late.
  const Pose2 odom_then{0.55, 0.0, 0.0};
  ASSERT_TRUE(frame.add_map_pose({550000, map_from_odom.compose(odom_then)}));
  const std::optional<Pose2> now = frame.to_map({2.0, 0.0, 0.0});
  ASSERT_TRUE(now);
  EXPECT_NEAR(now->x, 1.0, 1e-9);
  EXPECT_NEAR(now->y, 4.0, 1e-9);
  EXPECT_NEAR(now->theta, kPi / 2, 1e-9);
  // Out-of-order odometry and non-finite poses are refused.
  EXPECT_FALSE(frame.add_odometry({100, {0, 0, 0}}));
  EXPECT_FALSE(frame.add_map_pose({2100000, {NAN, 0, 0}}));
  EXPECT_THROW(MapFrameCorrection(0.0), std::invalid_argument);
}

TEST(Coverage, ReachableFreeSpaceKeepsTheFootprintClearAndStaysConnected) {
  // Two rooms joined by a doorway of 5 cells; a third room behind a 3-cell gap, too narrow for a
  // 0.1 m radius (centre cells exactly 0.1 m from the jambs: blocked); unknown cells never count.
  OccupancyGrid g = box_grid(60, 20, -100, true);
  fill_rect(g, 20, 0, 20, 19, 100);
  fill_rect(g, 20, 8, 20, 12, -100);  // doorway, 5 cells
  fill_rect(g, 40, 0, 40, 19, 100);
  fill_rect(g, 40, 9, 40, 11, -100);  // gap, 3 cells
  fill_rect(g, 5, 5, 6, 6, 0);        // an unknown patch in room 1
  const ReachableSpace r = reachable_free_space(g, g.cell_center({10, 10}), 0.1);
  auto in = [&](int x, int y) { return r.mask[static_cast<std::size_t>(y * 60 + x)] != 0; };
  EXPECT_TRUE(in(10, 10));
  EXPECT_TRUE(in(30, 10));   // through the doorway
  EXPECT_FALSE(in(50, 10));  // not through the gap
  EXPECT_FALSE(in(5, 5));    // unknown
  EXPECT_FALSE(in(2, 10));   // within 0.1 m of the wall at x = 0
  EXPECT_TRUE(in(3, 10));
  EXPECT_EQ(reachable_free_space(g, g.cell_center({0, 0}), 0.1).cells, 0u);  // a wall cell

  // Explored: reachable cells known in another map of any placement.
  OccupancyGrid explored(120, 40, 0.025, {0.0, 0.0});
  EXPECT_EQ(explored_coverage(r, g, explored).explored_cells, 0u);
  fill_rect(explored, 0, 0, 119, 39, -1);
  const Coverage all = explored_coverage(r, g, explored);
  EXPECT_EQ(all.explored_cells, r.cells);
  EXPECT_DOUBLE_EQ(all.fraction(), 1.0);
  EXPECT_EQ(count_free_cells(ascii_grid({"#.?", ".?#"})), 2u);
}

TEST(Maze, IsReproducibleConnectedAndHasItsStartAtTheOrigin) {
  MazeSpec spec;
  spec.name = "t";
  spec.columns = 5;
  spec.rows = 4;
  spec.start_column = 2;
  spec.start_row = 1;
  spec.seed = 3;
  const Maze a = generate_maze(spec);
  const Maze b = generate_maze(spec);
  EXPECT_EQ(format_map_text(a.grid), format_map_text(b.grid));
  spec.seed = 4;
  EXPECT_NE(format_map_text(generate_maze(spec).grid), format_map_text(a.grid));
  // The start (0, 0) is a free cell centre region; every maze cell's centre is reachable from it.
  const CellIndex s = a.grid.world_to_cell({0.0, 0.0});
  EXPECT_LT(a.grid.log_odds(s), 0);
  const ReachableSpace r = reachable_free_space(a.grid, {0.0, 0.0}, 0.1);
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.columns; ++i) {
      const Point2 p{(i - spec.start_column) * 0.6, (j - spec.start_row) * 0.6};
      const CellIndex c = a.grid.world_to_cell(p);
      EXPECT_TRUE(r.mask[static_cast<std::size_t>(c.y * a.grid.width() + c.x)]) << i << "," << j;
    }
  }
  EXPECT_GT(a.dead_ends, 0);
  // The outer wall encloses the maze: the margin stays unknown, the border cells are walls.
  EXPECT_EQ(a.grid.log_odds({0, 0}), 0);
  EXPECT_GT(a.grid.log_odds({10, 10}), 0);
}

TEST(Maze, RefusesBadSpecs) {
  MazeSpec spec;
  spec.corridor_m = 0.47;  // not a whole number of 5 cm cells
  EXPECT_THROW(generate_maze(spec), std::invalid_argument);
  spec = MazeSpec{};
  spec.start_column = 9;
  EXPECT_THROW(generate_maze(spec), std::invalid_argument);
  spec = MazeSpec{};
  spec.loop_fraction = 1.5;
  EXPECT_THROW(generate_maze(spec), std::invalid_argument);
}

TEST(Maze, CommittedMazeWorldsMatchTheGenerator) {
  const std::filesystem::path dir = botlab::test::source_dir() / "data" / "worlds" / "mazes";
  const auto mazes = project_mazes();
  ASSERT_GE(mazes.size(), 2u);
  for (const MazeSpec& spec : mazes) {
    const std::filesystem::path path = dir / (spec.name + ".map");
    std::ifstream in(path);
    ASSERT_TRUE(in) << path << " is missing; regenerate with botlab-mazes --out-dir data/worlds/mazes";
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), format_map_text(generate_maze(spec).grid))
        << path << " differs from the generator; regenerate with botlab-mazes --out-dir data/worlds/mazes";
  }
}

}  // namespace
}  // namespace botlab::explore
