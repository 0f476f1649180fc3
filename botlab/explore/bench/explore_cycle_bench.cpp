// A cycle of the explorer at building scale (Google Benchmark): a 1,000 x 1,000-cell (50 m x
// 50 m at 5 cm) building of 10 x 10 rooms joined by 1 m doors, mapped as a robot drives a
// serpentine through the doors: every 0.2 m (a SLAM map period at 0.4 m/s) 300 rays of up to
// 12 m are drawn with SLAM's occupancy mapper from the true pose, then Explorer::on_map runs one
// whole map update (holes, distance grid, frontiers, path cost field, target choice and A*).
// Timed: on_map only. ExploreCycle/incremental updates where the map changed (the default),
// ExploreCycle/incremental_whole_field_tour the same with the tour on the whole field
// (--tour-horizon 0), ExploreCycle/full recomputes everything per map (--full-recompute).
// Counters: per-stage p50 and p99 over the run's cycles [ms wall] (Explorer::cycles()),
// and the whole update's p50 / p99 in thread CPU time (cpu_*). One iteration is one map; a run is the
// first 300 maps (60 m of the drive, fixed) so both variants see the same maps.
// Run: explore_cycle_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "botlab/common/statistics.hpp"
#include "botlab/explore/explorer.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "sim/lib/grid_ray.hpp"
#include "sim/lib/world.hpp"
#include "sim/lib/world_builder.hpp"

namespace {

using namespace botlab;

constexpr double kRoomM = 5.0;
constexpr int kRooms = 10;

sim::World building() {
  const double size = kRoomM * kRooms;
  sim::GridBuilder b(size, size, 0.05, {0.0, 0.0}, sim::kFreeOdds);
  b.room({0.1, 0.1}, {size - 0.1, size - 0.1}, 0.1);
  for (int i = 1; i < kRooms; ++i) {
    const double c = i * kRoomM;
    b.fill_rect({c - 0.05, 0.0}, {c + 0.05, size}, sim::kWallOdds);
    b.fill_rect({0.0, c - 0.05}, {size, c + 0.05}, sim::kWallOdds);
  }
  // A door in the middle of every wall segment between two rooms.
  for (int i = 1; i < kRooms; ++i) {
    for (int j = 0; j < kRooms; ++j) {
      const double c = i * kRoomM;
      const double mid = (j + 0.5) * kRoomM;
      b.fill_rect({c - 0.05, mid - 0.5}, {c + 0.05, mid + 0.5}, sim::kFreeOdds);
      b.fill_rect({mid - 0.5, c - 0.05}, {mid + 0.5, c + 0.05}, sim::kFreeOdds);
    }
  }
  return sim::World(b.grid());
}

// Room centres in serpentine order, then points every 0.2 m along the straight legs between them
// (each leg passes through the door between neighbouring rooms).
std::vector<Pose2> serpentine() {
  std::vector<Point2> centres;
  for (int row = 0; row < kRooms; ++row) {
    for (int k = 0; k < kRooms; ++k) {
      const int col = row % 2 == 0 ? k : kRooms - 1 - k;
      centres.push_back({(col + 0.5) * kRoomM, (row + 0.5) * kRoomM});
    }
  }
  std::vector<Pose2> poses;
  for (std::size_t i = 0; i + 1 < centres.size(); ++i) {
    const Point2 a = centres[i], b = centres[i + 1];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double theta = std::atan2(b.y - a.y, b.x - a.x);
    for (double s = 0.0; s < len; s += 0.2)
      poses.push_back({a.x + s / len * (b.x - a.x), a.y + s / len * (b.y - a.y), theta});
  }
  return poses;
}

void draw_scan(const sim::World& world, const Pose2& pose, slam::OccupancyMapper& mapper, OccupancyGrid& map) {
  std::vector<slam::ScanRay> rays;
  for (int i = 0; i < 300; ++i) {
    const double angle = pose.theta + 2.0 * M_PI * i / 300.0;
    const sim::RayHit h = sim::cast_ray(world, {pose.x, pose.y}, angle, 12.0);
    rays.push_back(
        {{pose.x, pose.y}, {pose.x + h.range_m * std::cos(angle), pose.y + h.range_m * std::sin(angle)}, h.hit});
  }
  mapper.update(map, rays);
}

double pct(std::vector<double> v, double f) { return percentile(std::move(v), f).value_or(0.0); }

void BM_ExploreCycle(benchmark::State& state, bool incremental, double tour_horizon_m) {
  static const sim::World world = building();
  static const std::vector<Pose2> poses = serpentine();
  explore::ExplorerOptions options;
  options.incremental_updates = incremental;
  options.tour.horizon_m = tour_horizon_m;
  explore::Explorer explorer(options);
  slam::OccupancyMapper mapper;
  OccupancyGrid map(world.width(), world.height(), world.meters_per_cell(), world.origin());
  std::size_t k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Pose2& pose = poses[k % poses.size()];
    const TimestampUs utime = static_cast<TimestampUs>(k) * 500000;
    draw_scan(world, pose, mapper, map);
    explorer.on_pose(utime, pose);
    ++k;
    state.ResumeTiming();
    benchmark::DoNotOptimize(explorer.on_map(utime, map));
  }
  const explore::CycleStageSeries s = explore::stage_series(explorer.cycles());
  const struct {
    const char* name;
    const std::vector<double>& ms;
    double fraction;
  } counters[] = {
      {"holes_p50_ms", s.holes, 0.5},     {"dist_p50_ms", s.distance_grid, 0.5}, {"dist_p99_ms", s.distance_grid, 0.99},
      {"front_p50_ms", s.frontiers, 0.5}, {"cost_p50_ms", s.cost_field, 0.5},    {"cost_p99_ms", s.cost_field, 0.99},
      {"targ_p50_ms", s.targets, 0.5},    {"targ_p99_ms", s.targets, 0.99},      {"total_p50_ms", s.total, 0.5},
      {"total_p99_ms", s.total, 0.99},    {"cpu_p50_ms", s.total_cpu, 0.5},      {"cpu_p99_ms", s.total_cpu, 0.99}};
  for (const auto& c : counters) state.counters[c.name] = pct(c.ms, c.fraction);
}

BENCHMARK_CAPTURE(BM_ExploreCycle, incremental, true, explore::TourOptions{}.horizon_m)
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExploreCycle, incremental_whole_field_tour, true, 0.0)
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExploreCycle, full, false, explore::TourOptions{}.horizon_m)
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
