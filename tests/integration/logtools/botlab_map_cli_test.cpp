// botlab-map on real maps and on a malformed one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

std::pair<int, std::string> run_map_tool(const std::string& args) {
  auto r = test::run_command(BOTLAB_MAP_EXE, args);
  return {r.exit_code, r.output};
}

TEST(BotlabMapCli, InfoAndRenderARealMap) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const auto map = test::botlab_data("maps/obstacle_slam_10mx10m_5cm.map").string();
  auto [code, out] = run_map_tool("info --json " + map);
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["width"], 200);
  EXPECT_EQ(j["occupied_cells"].get<int>() + j["free_cells"].get<int>() + j["unknown_cells"].get<int>(), 40000);
  const auto png = test::scratch_dir("map_cli") / "obstacle.png";
  std::tie(code, out) = run_map_tool("render " + map + " --png " + png.string());
  ASSERT_EQ(code, 0) << out;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(BotlabMapCli, MalformedMapNamesFileAndLine) {
  const auto dir = test::scratch_dir("map_cli_bad");
  const auto bad = (dir / "bad.map").string();
  std::ofstream(bad) << "0 0 3 2 0.05\n1 2 3 \n1 x 3 \n";
  const auto [code, out] = run_map_tool("info " + bad);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find(bad + ":3: value 2 'x' is not an integer"), std::string::npos) << out;
}

struct DistanceCell {
  int x = 0, y = 0;
  double x_m = 0, y_m = 0;
  int log_odds = 0;
  double distance_m = 0;
};

std::vector<DistanceCell> read_distance_csv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<DistanceCell> cells;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    DistanceCell c;
    char comma = 0;
    std::string distance;
    ss >> c.x >> comma >> c.y >> comma >> c.x_m >> comma >> c.y_m >> comma >> c.log_odds >> comma >> distance;
    c.distance_m = std::stod(distance);  // also reads "inf"
    cells.push_back(c);
  }
  return cells;
}

// The shipped 3 x 3 maze: every cell's distance is the brute-force nearest obstacle centre.
TEST(BotlabMapCli, DistancesMatchABruteForceOnAShippedMaze) {
  const auto map = (test::source_dir() / "data/worlds/mazes/maze_small_3x3_0p5m.map").string();
  const auto dir = test::scratch_dir("map_cli_distances");
  const auto csv = (dir / "d.csv").string(), png = (dir / "d.png").string();
  auto [code, out] = run_map_tool("distances " + map + " --csv " + csv + " --png " + png);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("largest distance"), std::string::npos) << out;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  std::string header;
  const auto cells = read_distance_csv(csv, &header);
  EXPECT_EQ(header, "cell_x,cell_y,x_m,y_m,log_odds,distance_m");
  std::tie(code, out) = run_map_tool("info --json " + map);
  ASSERT_EQ(code, 0) << out;
  const auto info = nlohmann::json::parse(out);
  const int width = info["width"], height = info["height"];
  const double mpc = info["meters_per_cell"];
  ASSERT_EQ(cells.size(), static_cast<std::size_t>(width * height));
  std::vector<const DistanceCell*> obstacles;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    // Row y = 0 first, x fastest; the centre is origin + (index + 0.5) cells.
    ASSERT_EQ(c.x, static_cast<int>(i % static_cast<std::size_t>(width)));
    ASSERT_EQ(c.y, static_cast<int>(i / static_cast<std::size_t>(width)));
    EXPECT_NEAR(c.x_m, info["origin"][0].get<double>() + (c.x + 0.5) * mpc, 1e-8);
    EXPECT_NEAR(c.y_m, info["origin"][1].get<double>() + (c.y + 0.5) * mpc, 1e-8);
    if (c.log_odds >= 0) obstacles.push_back(&c);  // BotLab's rule: occupied and unknown
  }
  ASSERT_FALSE(obstacles.empty());
  double largest = 0;
  for (const auto& c : cells) {
    double best = std::numeric_limits<double>::infinity();
    for (const DistanceCell* o : obstacles) best = std::min(best, std::hypot(c.x_m - o->x_m, c.y_m - o->y_m));
    ASSERT_NEAR(c.distance_m, best, 1e-5) << "cell " << c.x << "," << c.y;
    largest = std::max(largest, best);
  }
  EXPECT_GT(largest, 0.2);  // 0.5 m corridors: a corridor's middle is ~0.2 m from its walls
}

TEST(BotlabMapCli, DistancesWithUnknownAsFreeAndBadOptions) {
  const auto dir = test::scratch_dir("map_cli_distances_unknown");
  const auto map = (dir / "m.map").string(), csv = (dir / "d.csv").string();
  // 4 x 1 cells: occupied, unknown, free, free.
  std::ofstream(map) << "0 0 4 1 0.1\n100 0 -100 -100\n";
  auto [code, out] = run_map_tool("distances " + map + " --csv " + csv + " --obstacle-min-log-odds 1");
  ASSERT_EQ(code, 0) << out;
  std::string header;
  auto cells = read_distance_csv(csv, &header);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_DOUBLE_EQ(cells[0].distance_m, 0.0);
  EXPECT_NEAR(cells[1].distance_m, 0.1, 1e-6);
  EXPECT_NEAR(cells[3].distance_m, 0.3, 1e-6);
  std::tie(code, out) = run_map_tool("distances " + map + " --csv " + csv);  // unknown is an obstacle
  ASSERT_EQ(code, 0) << out;
  cells = read_distance_csv(csv, &header);
  EXPECT_DOUBLE_EQ(cells[1].distance_m, 0.0);
  EXPECT_NEAR(cells[3].distance_m, 0.2, 1e-6);
  // No obstacle at all: inf, not a number that looks like a distance.
  std::ofstream(map) << "0 0 2 1 0.1\n-5 -5\n";
  std::tie(code, out) = run_map_tool("distances " + map + " --csv " + csv);
  ASSERT_EQ(code, 0) << out;
  cells = read_distance_csv(csv, &header);
  EXPECT_TRUE(std::isinf(cells[0].distance_m));
  std::tie(code, out) = run_map_tool("distances " + map + " --csv " + csv + " --obstacle-min-log-odds 129");
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("--obstacle-min-log-odds"), std::string::npos) << out;
  std::tie(code, out) = run_map_tool("distances " + map);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("--csv"), std::string::npos) << out;
}

}  // namespace
}  // namespace botlab
