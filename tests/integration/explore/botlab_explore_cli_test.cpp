// `botlab explore` end to end on the project's small maze: simulator, full SLAM, exploration and
// motion control in one process on simulated time. Properties, not golden numbers: the run
// completes, explores the reachable free space, comes home and never touches a wall; the same
// seed gives the same report; bad input is refused before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/explore/runner/explore_run.hpp"
#include "botlab/explore/runner/run_outputs.hpp"
#include "botlab/messages/log_file.hpp"

namespace botlab::explore {
namespace {

namespace fs = std::filesystem;

std::string small_maze() { return (botlab::test::source_dir() / "data/worlds/mazes/maze_small_3x3_0p5m.map").string(); }

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(BotlabExplore, ExploresTheSmallMazeAndComesHome) {
  const fs::path out = botlab::test::scratch_dir("explore_small_maze");
  const auto r = botlab::test::run_command(
      BOTLAB_EXE, "explore --world " + small_maze() + " --seed 3 --out " + out.string() + " --max-time 300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("COMPLETED_EXPLORATION"), std::string::npos) << r.output;

  const nlohmann::json report = read_json(out / "report.json");
  EXPECT_EQ(report["final_state"], "COMPLETED_EXPLORATION");
  EXPECT_GE(report["explored_fraction"].get<double>(), 0.95);
  EXPECT_LE(report["final_distance_to_home_m"].get<double>(), 0.05);
  EXPECT_EQ(report["collisions"].get<int>(), 0);
  // SLAM maps the simulator's grid world with the grid-world settings (botlab/slam/world_model.hpp):
  // wall faces on cell boundaries stay thin. Measured 0.994-0.996 on seeds 1-5 (0.89 before, when
  // the mapper thickened every wall by its face cells); see botlab/explore/README.md.
  EXPECT_GE(report["map_agreement"].get<double>(), 0.98);
  // The states BotLab's exploration goes through, in order, with non-decreasing times.
  std::vector<std::string> states;
  double last_time = 0.0;
  for (const auto& s : report["states"]) {
    states.push_back(s["state"]);
    EXPECT_GE(s["time_s"].get<double>(), last_time);
    last_time = s["time_s"].get<double>();
  }
  EXPECT_EQ(states,
            (std::vector<std::string>{"INITIALIZING", "EXPLORING_MAP", "RETURNING_HOME", "COMPLETED_EXPLORATION"}));

  // The other outputs: the final map, its picture, and a log with every channel.
  const OccupancyGrid map = read_map_file((out / "map.map").string());
  EXPECT_GT(map.width(), 0);
  EXPECT_GT(fs::file_size(out / "map.png"), 1000u);
  std::set<std::string> channels;
  for (const LogEvent& e : read_log_file((out / "run.log").string())) channels.insert(e.channel);
  for (const char* ch : {"LIDAR", "ODOMETRY", "MBOT_ENCODERS", "MBOT_IMU", "TRUE_POSE", "MBOT_MOTOR_COMMAND",
                         "SLAM_POSE", "SLAM_MAP", "CONTROLLER_PATH", "EXPLORATION_STATUS"}) {
    EXPECT_TRUE(channels.count(ch)) << ch;
  }
}

TEST(BotlabExplore, SameSeedSameReport) {
  ExploreRunOptions o = default_run_options();
  o.world_path = small_maze();
  o.seed = 5;
  o.max_sim_time_s = 300;
  nlohmann::json a = report_to_json(run_exploration(o));
  nlohmann::json b = report_to_json(run_exploration(o));
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("wall_time_s");
    j->erase("setup_wall_time_s");
    j->erase("timing");
    j->erase("speedup");
    (*j)["targets"].erase("at_least_20x_real_time");
  }
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a["final_state"], "COMPLETED_EXPLORATION");
}

TEST(BotlabExplore, RefusesAStartInCollision) {
  // The start cell spans x in [-0.25, 0.25]; the wall east of it x in [0.25, 0.35].
  const auto r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + small_maze() + " --start 0.3,0,0 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("collision with wall cell"), std::string::npos) << r.output;
}

TEST(BotlabExplore, RefusesAWorldWithoutFreeSpaceAndAStartOffIt) {
  const fs::path dir = botlab::test::scratch_dir("explore_bad_worlds");
  OccupancyGrid unknown(40, 40, 0.05, {-1.0, -1.0});  // nothing known, nothing free
  write_map_file(unknown, (dir / "unknown.map").string());
  auto r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + (dir / "unknown.map").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no free cells"), std::string::npos) << r.output;

  r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + small_maze() + " --start 20,20,0 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("outside the world's grid"), std::string::npos) << r.output;

  // In the unknown margin outside the maze: open to the simulator, but not free space.
  r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + small_maze() + " --start -1.3,-1.3,0 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no reachable free space"), std::string::npos) << r.output;

  r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + (dir / "missing.map").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.map"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace botlab::explore

namespace botlab::explore {
namespace {

// A w x h world: free inside, walls (`closed`) or free up to the grid's edge on the east side.
OccupancyGrid room_world(int w, int h, bool closed_east) {
  OccupancyGrid g(w, h, 0.05, {-0.05 * w / 2, -0.05 * h / 2});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool wall = x == 0 || y == 0 || y == h - 1 || (x == w - 1 && closed_east);
      g.set_log_odds({x, y}, wall ? CellOdds{127} : CellOdds{-127});
    }
  }
  return g;
}

TEST(BotlabExplore, AStartInAClosedRoomCompletesWithNothingToExplore) {
  const fs::path dir = botlab::test::scratch_dir("explore_closed_room");
  write_map_file(room_world(14, 14, true), (dir / "room.map").string());
  const auto r = botlab::test::run_command(
      BOTLAB_EXE, "explore --world " + (dir / "room.map").string() + " --max-time 60 --out " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("COMPLETED_EXPLORATION"), std::string::npos) << r.output;
  const nlohmann::json j = read_json(dir / "run" / "report.json");
  EXPECT_TRUE(j["world_closed"].get<bool>());
  EXPECT_EQ(j["explored_fraction"], 1.0);
  EXPECT_LT(j["driven_m"].get<double>(), 0.1);
  fs::remove_all(dir);
}

TEST(BotlabExplore, AWorldOpenToItsEdgeIsReportedAsNotClosed) {
  const fs::path dir = botlab::test::scratch_dir("explore_open_world");
  write_map_file(room_world(30, 14, false), (dir / "open.map").string());
  const auto r = botlab::test::run_command(
      BOTLAB_EXE, "explore --world " + (dir / "open.map").string() + " --max-time 30 --out " + (dir / "run").string());
  EXPECT_NE(r.output.find("the world is not closed"), std::string::npos) << r.output;
  const nlohmann::json j = read_json(dir / "run" / "report.json");
  EXPECT_FALSE(j["world_closed"].get<bool>());
  EXPECT_GT(j["open_edge_cells"].get<int>(), 0);
  fs::remove_all(dir);
}

TEST(BotlabExplore, AWorldTooLargeForMemoryIsRefusedFromItsHeader) {
  const fs::path dir = botlab::test::scratch_dir("explore_huge_world");
  {
    std::ofstream out(dir / "huge.map");
    out << "0 0 200000 200000 0.05\n-1 -1\n";
  }
  const auto r = botlab::test::run_command(BOTLAB_EXE, "explore --world " + (dir / "huge.map").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("huge.map:1:"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace botlab::explore
