// Planning benchmarks (Google Benchmark):
//   DistanceGrid/*      exact EDT of a 300 x 300 map (target <= 2 ms), with OpenCV's exact
//                       distanceTransform (DIST_L2, DIST_MASK_PRECISE) on the same map to compare;
//   Astar/NAME/qK       each query of the BotLab problems in ../shared/data/botlab/astar and
//                       astar-w20 (target: median over queries <= 1 ms). Problems are skipped
//                       when the data is absent; malformed poses files are skipped.
// Run: planning_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "botlab/common/map_file.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/planning/astar_harness.hpp"
#include "botlab/planning/distance_grid.hpp"
#include "botlab/planning/poses_file.hpp"

namespace {

using namespace botlab;
using namespace botlab::planning;

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("BOTLAB_SHARED_DATA")) return std::filesystem::path(env) / "botlab";
  return std::filesystem::path(BOTLAB_SHARED_DATA_DIR) / "botlab";
}

// A 300 x 300 map at 5 cm: free inside a wall border, 2 % occupied cells in random clusters and
// an unknown block, fixed seed.
OccupancyGrid synthetic_map() {
  OccupancyGrid map(300, 300, 0.05, {-7.5, -7.5});
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> coord(0, 299);
  for (int y = 0; y < 300; ++y) {
    for (int x = 0; x < 300; ++x) {
      const bool border = x == 0 || y == 0 || x == 299 || y == 299;
      map.set_log_odds({x, y}, border ? 127 : -127);
    }
  }
  for (int i = 0; i < 600; ++i) {
    const int cx = coord(rng), cy = coord(rng);
    for (int k = 0; k < 3; ++k) map.set_log_odds({cx + k % 2, cy + k / 2}, 100);
  }
  for (int y = 200; y < 240; ++y) {
    for (int x = 40; x < 90; ++x) map.set_log_odds({x, y}, 0);
  }
  return map;
}

void BM_DistanceGrid(benchmark::State& state, OccupancyGrid map) {
  DistanceGrid grid(map);
  for (auto _ : state) {
    grid.update(map);
    benchmark::DoNotOptimize(grid.distances_m().data());
  }
  state.counters["cells"] = static_cast<double>(map.num_cells());
}

void BM_OpenCvPrecise(benchmark::State& state, OccupancyGrid map) {
  cv::Mat free_mask(map.height(), map.width(), CV_8U);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      free_mask.at<uint8_t>(y, x) = map.log_odds({x, y}) < 0 ? 255 : 0;
    }
  }
  cv::Mat dist;
  for (auto _ : state) {
    cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    benchmark::DoNotOptimize(dist.data);
  }
}

void BM_Astar(benchmark::State& state, std::shared_ptr<DistanceGrid> grid, PlanningQuery query) {
  AstarPlanner planner;
  planner.prepare(*grid);
  std::size_t expansions = 0;
  bool found = false;
  for (auto _ : state) {
    const PlanResult r = planner.plan(*grid, query.start, query.goal);
    expansions = r.expansions;
    found = r.found();
    benchmark::DoNotOptimize(r.waypoints.data());
  }
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["found"] = found ? 1.0 : 0.0;
}

void register_problems(const std::string& set) {
  const auto dir = data_dir() / set;
  if (!std::filesystem::is_directory(dir)) {
    std::cerr << "planning_bench: " << dir << " not found, skipping the " << set << " problems\n";
    return;
  }
  for (const auto& name : find_problems(dir)) {
    OccupancyGrid map;
    std::vector<PlanningQuery> queries;
    try {
      map = read_map_file((dir / (name + ".map")).string());
      queries = read_poses_file((dir / (name + "_poses.txt")).string());
    } catch (const std::exception& e) {
      std::cerr << "planning_bench: skipping " << set << "/" << name << ": " << e.what() << "\n";
      continue;
    }
    auto grid = std::make_shared<DistanceGrid>(map);
    if (map.width() == 300 && map.height() == 300 && set == "astar" && name == "narrow") {
      benchmark::RegisterBenchmark("DistanceGrid/astar_narrow_300x300", BM_DistanceGrid, map)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark("OpenCvPrecise/astar_narrow_300x300", BM_OpenCvPrecise, map)
          ->Unit(benchmark::kMicrosecond);
    }
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const std::string bench_name = "Astar/" + set + "/" + name + "/q" + std::to_string(i + 1);
      benchmark::RegisterBenchmark(bench_name.c_str(), BM_Astar, grid, queries[i])->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const OccupancyGrid synthetic = synthetic_map();
  benchmark::RegisterBenchmark("DistanceGrid/synthetic_300x300", BM_DistanceGrid, synthetic)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("OpenCvPrecise/synthetic_300x300", BM_OpenCvPrecise, synthetic)
      ->Unit(benchmark::kMicrosecond);
  register_problems("astar");
  register_problems("astar-w20");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
