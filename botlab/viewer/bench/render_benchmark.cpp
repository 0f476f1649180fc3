// Rendering speed of the viewer (Google Benchmark): one 1000 x 800 frame of a 300 x 300 map
// (5 cm cells) with 500 particles, a 300-ray scan, a 20-waypoint path, three 3000-point traces
// and the heads-up display; frames per second are reported as items_per_second.
//   Render/fit            the whole map in view (default layers)
//   Render/fit_distances  the same with the obstacle distance layer
//   Render/zoom4          4x zoomed in on the robot
//   MapLayers/update      distance grid + frontiers for a new map (once per SLAM_MAP)
// Run: viewer_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "botlab/viewer/map_layers.hpp"
#include "botlab/viewer/renderer.hpp"
#include "botlab/viewer/view_transform.hpp"

namespace {

using namespace botlab;
using namespace botlab::viewer;

Scene synthetic_scene() {
  Scene scene;
  OccupancyGrid map(300, 300, 0.05, {-7.5, -7.5});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(5, 294);
  for (int y = 0; y < 300; ++y) {
    for (int x = 0; x < 300; ++x) {
      const bool wall = x < 3 || y < 3 || x > 296 || y > 296;
      const bool unknown = x > 220 && y > 220;
      map.set_log_odds({x, y}, static_cast<CellOdds>(wall ? 100 : unknown ? 0 : -90));
    }
  }
  for (int k = 0; k < 60; ++k) {
    const int x0 = cell(rng), y0 = cell(rng);
    for (int y = y0; y < std::min(y0 + 6, 297); ++y) {
      for (int x = x0; x < std::min(x0 + 6, 297); ++x) map.set_log_odds({x, y}, 110);
    }
  }
  scene.map = std::move(map);
  scene.map_version = 1;
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<Particle> particles;
  for (int i = 0; i < 500; ++i)
    particles.push_back({{1.0 + noise(rng), 0.5 + noise(rng), 0.3 + noise(rng)}, 1.0 / 500});
  scene.particles = particles;
  std::vector<Pose2> path;
  for (int i = 0; i < 20; ++i) path.push_back({1.0 + 0.25 * i, 0.5 + 0.1 * i, 0.0});
  scene.path = path;
  const TraceOptions traces;
  for (std::size_t s = 0; s < kNumPoseSources; ++s) {
    for (int i = 0; i < 3000; ++i) {
      const double a = i * 2e-3;
      scene.poses[s].add({i, {5.0 * std::cos(a) + 0.02 * static_cast<double>(s), 5.0 * std::sin(a), a}}, traces);
    }
  }
  SceneScan scan;
  for (int i = 0; i < 300; ++i) {
    const double a = 2 * kPi * i / 300.0;
    scan.rays.push_back({{1.0, 0.5}, {1.0 + 3.0 * std::cos(a), 0.5 + 3.0 * std::sin(a)}, true});
  }
  scene.scan = scan;
  scene.has_events = true;
  return scene;
}

void render(benchmark::State& state, bool distances, double zoom) {
  const Scene scene = synthetic_scene();
  MapLayers layers;
  layers.update(scene);
  Renderer renderer;
  renderer.options().layers.set(Layer::kDistances, distances);
  ViewTransform view = ViewTransform::fit(content_box(scene), {1000, 800});
  if (zoom != 1.0) {
    view.center_on({1.0, 0.5});
    view.zoom_at({500, 400}, zoom);
  }
  Annotations a;
  a.title = "benchmark";
  a.time_line = "t 1.00 s of 2.00 s";
  a.slider = 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, layers, view, a).data);
  state.SetItemsProcessed(state.iterations());
}

void BM_Layers(benchmark::State& state) {
  Scene scene = synthetic_scene();
  MapLayers layers;
  for (auto _ : state) {
    ++scene.map_version;
    benchmark::DoNotOptimize(layers.update(scene));
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(render, fit, false, 1.0)->Name("Render/fit")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render, fit_distances, true, 1.0)->Name("Render/fit_distances")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render, zoom4, false, 4.0)->Name("Render/zoom4")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Layers)->Name("MapLayers/update")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
