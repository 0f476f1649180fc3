// Simulator throughput: simulated seconds per wall second of the whole loop (1 kHz physics,
// 100 Hz firmware, a 300-ray 10 Hz lidar, an open-loop square, the realistic noise preset), and
// the same loop without the lidar, with the LCM log written, with the ideal preset (no slip or
// sensor noise to draw), and pressing on a wall, so the cost of each part is the difference of
// two rows. Worlds: the project's room (always) and BotLab's obstacle arena (when
// ../shared/data is present). Rates are per CPU second of the one thread the simulation runs
// on, so a busy shared machine does not distort them.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "botlab/messages/log_file.hpp"
#include "sim/lib/grid_ray.hpp"
#include "sim/lib/noise_presets.hpp"
#include "sim/lib/project_worlds.hpp"
#include "sim/lib/scripts.hpp"
#include "sim/lib/simulation.hpp"
#include "sim/lib/world.hpp"
#include "sim/node/message_observer.hpp"

namespace botlab::sim {
namespace {

constexpr double kRunS = 20.0;  // simulated per iteration

const World& room() {
  static const World w(project_worlds().front().grid);
  return w;
}

const std::string kObstacleMap = std::string(BOTLAB_SHARED_DATA_DIR) + "/botlab/maps/obstacle_slam_10mx10m_5cm.map";

enum class Variant { kFull, kNoLidar, kWithLog, kIdealNoise, kPressingOnWall };

void simulate(benchmark::State& state, const World& world, Variant variant) {
  SimOptions options;
  if (variant == Variant::kIdealNoise) apply_noise_preset(NoisePreset::kIdeal, options);
  options.lidar.enabled = variant != Variant::kNoLidar;
  std::vector<MotorCommand> script =
      variant == Variant::kPressingOnWall ? constant_script(0.5, 0.0, kRunS, 20.0) : square_script({});
  const std::string log_path = (std::filesystem::temp_directory_path() / "botlab_sim_bench.log").string();
  uint64_t messages = 0;
  for (auto _ : state) {
    CommandList commands(script);
    Simulation sim(world, options, commands);
    std::optional<LogWriter> writer;
    std::optional<MessageObserver> out;
    if (variant == Variant::kWithLog) {
      writer.emplace(log_path);
      out.emplace(log_publisher(*writer));
      sim.add_observer(*out);
    }
    sim.run_until(seconds_to_us(kRunS));
    if (out) messages += out->messages();
    benchmark::DoNotOptimize(sim.true_pose());
  }
  std::filesystem::remove(log_path);
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(kRunS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  if (messages > 0) {
    state.counters["messages_per_s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
  }
}

void BM_Room(benchmark::State& state, Variant variant) { simulate(state, room(), variant); }

void BM_ObstacleArena(benchmark::State& state, Variant variant) {
  if (!std::filesystem::exists(kObstacleMap)) {
    state.SkipWithError("../shared/data not found");
    return;
  }
  static const World arena = World::from_map_file(kObstacleMap);
  simulate(state, arena, variant);
}

// One scan's worth of rays from the room's centre: the lidar's ray casting alone.
void BM_CastScan(benchmark::State& state) {
  const World& w = room();
  for (auto _ : state) {
    for (int i = 0; i < 300; ++i) {
      benchmark::DoNotOptimize(cast_ray(w, {0.1, -0.2}, i * (2.0 * kPi / 300.0), 12.0));
    }
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(300.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Room, full, Variant::kFull)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Room, no_lidar, Variant::kNoLidar)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Room, with_log, Variant::kWithLog)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Room, ideal_noise, Variant::kIdealNoise)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Room, pressing_on_wall, Variant::kPressingOnWall)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleArena, full, Variant::kFull)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ObstacleArena, with_log, Variant::kWithLog)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CastScan)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace botlab::sim

BENCHMARK_MAIN();
