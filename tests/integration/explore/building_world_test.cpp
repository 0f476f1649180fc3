// Building worlds made at test time from the shared Radish logs (never committed): the world
// tool's output is closed and what the lidar saw, and `botlab explore` explores a small building
// world cut from freiburg-079 end to end. Skipped with a message when ../shared/data is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "botlab/common/map_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path radish(const std::string& name) {
  return botlab::test::shared_data_dir() / "radish" / (name + "-corrected.log.gz");
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// botlab-log import-carmen, then botlab-sim-worlds from-log; returns the tool's JSON report.
nlohmann::json make_world(const std::string& dataset, const fs::path& dir, const std::string& import_args,
                          const std::string& world_args) {
  const fs::path log = dir / (dataset + ".log");
  const auto imported = botlab::test::run_command(
      BOTLAB_LOG_EXE, "import-carmen " + radish(dataset).string() + " -o " + log.string() + " " + import_args);
  EXPECT_EQ(imported.exit_code, 0) << imported.output;
  const auto made = botlab::test::run_command(
      BOTLAB_SIM_WORLDS_EXE, "from-log " + log.string() + " -o " + (dir / "world.map").string() + " --png " +
                                 (dir / "world.png").string() + " --json " + (dir / "world.json").string() + " " +
                                 world_args);
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return read_json(dir / "world.json");
}

TEST(BuildingWorld, FromLogIsClosedAndHoldsWhatTheLidarSaw) {
  if (!fs::exists(radish("aces"))) GTEST_SKIP() << "shared data not found: " << radish("aces");
  const fs::path dir = botlab::test::scratch_dir("building_world_aces");
  const nlohmann::json j = make_world("aces", dir, "", "");
  const botlab::OccupancyGrid world = botlab::read_map_file((dir / "world.map").string());
  ASSERT_GT(world.num_cells(), 0u);
  std::size_t free_cells = 0;
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      const int v = world.log_odds({x, y});
      ASSERT_TRUE(v == 127 || v == -127) << x << "," << y;
      const bool edge = x == 0 || y == 0 || x == world.width() - 1 || y == world.height() - 1;
      if (edge) {
        ASSERT_EQ(v, 127) << "open space at the edge, cell " << x << "," << y;
      }
      free_cells += v < 0;
    }
  }
  EXPECT_EQ(j["free_cells"].get<std::size_t>(), free_cells);
  EXPECT_EQ(j["scans"]["drawn"], 440);
  // ACES: a 40 m square of corridors and the rooms seen through doors; hundreds of square metres
  // of floor, not the whole box.
  EXPECT_GT(j["free_area_m2"].get<double>(), 300.0);
  EXPECT_LT(free_cells, world.num_cells() / 2);
  EXPECT_TRUE(j["start_clear"].get<bool>());
  EXPECT_GE(j["start_clearance_m"].get<double>(), 0.3);
  EXPECT_TRUE(fs::exists(dir / "world.png"));
  fs::remove_all(dir);
}

TEST(BuildingWorld, ExploresASmallBuildingCutFromFreiburg079) {
  if (!fs::exists(radish("freiburg-079"))) GTEST_SKIP() << "shared data not found: " << radish("freiburg-079");
  const fs::path dir = botlab::test::scratch_dir("building_world_fr079");
  // The first 60 scans (a 10 m stretch of corridor), rays up to 6 m.
  const nlohmann::json w = make_world("freiburg-079", dir, "--max-scans 60", "--max-range 6");
  ASSERT_TRUE(w["start_clear"].get<bool>()) << w.dump();
  const auto& s = w["start"];
  const std::string start = std::to_string(s[0].get<double>()) + "," + std::to_string(s[1].get<double>()) + "," +
                            std::to_string(s[2].get<double>());
  const auto r = botlab::test::run_command(
      BOTLAB_EXE, "explore --world " + (dir / "world.map").string() + " --start " + start +
                      " --seed 1 --max-time 600 --no-particles --quiet --out " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = read_json(dir / "run" / "report.json");
  EXPECT_EQ(report["final_state"], "COMPLETED_EXPLORATION");
  EXPECT_GE(report["explored_fraction"].get<double>(), 0.95);
  EXPECT_GE(report["map_agreement_off_wall_faces"].get<double>(), 0.95);
  EXPECT_LE(report["final_distance_to_home_m"].get<double>(), 0.05);
  EXPECT_EQ(report["collisions"], 0);
  EXPECT_EQ(report["contact_steps"], 0);
  // Any exploration that comes home drives at least the coverage lower bound.
  EXPECT_GE(report["driven_m"].get<double>(), report["coverage_lower_bound_m"].get<double>());
  // The report's timing and frontier series are there (values are measurements, not checked).
  EXPECT_GT(report["timing"]["explorer_cycle_ms"]["total"]["count"].get<int>(), 10);
  EXPECT_FALSE(report["frontiers_over_time"]["samples"].empty());
  fs::remove_all(dir);
}

}  // namespace
