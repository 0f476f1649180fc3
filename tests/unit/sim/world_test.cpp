#include "sim/lib/world.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "botlab/common/input_error.hpp"
#include "botlab/common/map_file.hpp"
#include "sim/lib/collision.hpp"
#include "sim/lib/project_worlds.hpp"
#include "sim/lib/world_builder.hpp"

namespace botlab::sim {
namespace {

TEST(World, OnlyPositiveLogOddsAreWalls) {
  OccupancyGrid g(3, 1, 0.05, {-1.0, 2.0});
  g.set_log_odds({0, 0}, -5);
  g.set_log_odds({1, 0}, 0);
  g.set_log_odds({2, 0}, 1);
  const World w(g);
  EXPECT_FALSE(w.is_wall(0, 0));
  EXPECT_FALSE(w.is_wall(1, 0));
  EXPECT_TRUE(w.is_wall(2, 0));
  EXPECT_FALSE(w.is_wall(3, 0));  // outside the grid
  EXPECT_FALSE(w.is_wall(-1, 0));
  EXPECT_EQ(w.wall_count(), 1u);
  EXPECT_EQ(w.cell_at({-0.874, 2.01}), (CellIndex{2, 0}));
  EXPECT_TRUE(w.in_grid(Point2{-0.86, 2.04}));
  EXPECT_FALSE(w.in_grid(Point2{-0.84, 2.04}));
}

TEST(World, MissingFileIsAnInputError) { EXPECT_THROW(World::from_map_file("/nonexistent/world.map"), InputError); }

TEST(World, GridBuilderFillsWholeCells) {
  GridBuilder b(1.0, 1.0, 0.05, {0.0, 0.0}, kFreeOdds);
  b.fill_rect({0.2, 0.2}, {0.3, 0.25}, kWallOdds);
  const World w(b.grid());
  EXPECT_EQ(w.wall_count(), 2u);  // cells (4, 4) and (5, 4)
  EXPECT_TRUE(w.is_wall(4, 4));
  EXPECT_TRUE(w.is_wall(5, 4));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProjectWorlds, CommittedMapsAreWhatTheGeneratorMakes) {
  for (const ProjectWorld& pw : project_worlds()) {
    const std::string path = std::string(BOTLAB_SOURCE_DIR) + "/data/worlds/" + pw.name + ".map";
    EXPECT_EQ(slurp(path), format_map_text(pw.grid))
        << path << " differs: regenerate with botlab-sim-worlds --out-dir data/worlds";
  }
}

TEST(ProjectWorlds, StartPosesAreFree) {
  for (const ProjectWorld& pw : project_worlds()) {
    const World w(pw.grid);
    const FootprintCollider c(w, 0.1);
    EXPECT_TRUE(w.in_grid(Point2{pw.start.x, pw.start.y})) << pw.name;
    EXPECT_FALSE(c.overlaps({pw.start.x, pw.start.y})) << pw.name;
    EXPECT_GT(w.wall_count(), 0u);
  }
}

}  // namespace
}  // namespace botlab::sim
