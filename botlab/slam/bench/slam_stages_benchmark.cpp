// The stages of full SLAM one at a time, on seeded synthetic worlds (no data needed), so that
// each stage's cost per call, and how it depends on the map's area, can be read off
// (issue 11: "per-scan time independent of map area", "a benchmark per stage").
//
// The world: a closed 9.6 m x 9.6 m office (rooms, doorways, a corridor, pillars and furniture at
// seeded places) centred on the origin, so that it fits the smallest map (200 x 200 cells of
// 5 cm) and every ray of a scan taken inside it ends inside every map; on larger maps the rest
// of the area is a building of 6 m rooms drawn straight into the grid (walls +100, floor -100),
// which no scan from the office sees but the likelihood field must cover. Scans: 360 rays over
// a full turn, 10 m maximum range, ranges cast exactly against the wall segments plus seeded
// Gaussian noise of 1 cm; the robot drives along the office's corridor.
//
//   BM_MapperUpdate/N            one scan into an N x N map (OccupancyMapper::update)
//   BM_LikelihoodFieldRebuild/N/F  the whole field of an N x N building map; F = 0 the
//                                cell-centres field, F = 1 the observed-faces field (every
//                                simulated world's, botlab/slam/world_model.hpp)
//   BM_LikelihoodFieldUpdate/N/S/F one scan's state flips (LikelihoodField::update) on an N x N
//                                map whose office S earlier scans had mapped (0: unknown); F as above
//   BM_ScanMatch/W/N             ScanMatcher::match in the mapped office on an N x N map, with
//                                the front end's window (W = 0: 0.3 m, 0.1 rad) or the loop
//                                closure's (W = 1: 1.5 m, 0.3 rad)
//   BM_LoopClosure/K             LoopClosingBackend::add_scan on a corridor ring (20 m x 12 m,
//                                2 m wide) whose front end drifted 0.5 m in its 56 m lap, over the
//                                20 m past the start, timed only for the calls that closed the
//                                loop (K = 1: search, candidate submaps, match, optimisation) or,
//                                K = 0, for the calls that searched in a back end whose
//                                verification refuses every match (the search alone); one
//                                iteration is the whole return, `calls` the timed calls in it
//   BM_LoopClosureRedraw/N       LoopClosingBackend::redraw of that run's 152 scans into an N x N map
//   BM_PoseGraphOptimize/N       PoseGraph::optimize on an N-node chain (laps of the ring) with a
//                                closure every 100 nodes
//   BM_ParticleFilterPredict/P   ParticleFilter::predict of P particles
//   BM_ParticleFilterUpdate/P/T  ParticleFilter::update (every particle's likelihood-field
//                                weight, estimate, resampling when due) on T threads (0: all)
//   BM_ImprovedProposal/P        the scan-matched proposal around a given match: moments,
//                                proposal, every particle moved and its weight corrected
//   BM_SlamCoreScan/N/P/G        all of it: SlamCore in full SLAM with P particles on an N x N map
//                                (G = 1: with slam::assume_grid_world, the observed-faces field),
//                                fed the corridor's 24 scans (5 Hz, 0.3 m apart: sparse, so the
//                                scan-matched proposal and the back end engage) and its odometry;
//                                the first scan (the first field rebuild) untimed; items = scans
// Setup (world, maps, scans, fields, filters, copies of graphs and back ends) stays outside the
// timed region (PauseTiming); counters give the work done (rays, cells, flips, candidates, ...).
// CPU time is the whole process's (MeasureProcessCPUTime): the filter's TBB threads and OpenCV's
// distance transform work on more than the calling thread.
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"
#include "botlab/slam/action_model.hpp"
#include "botlab/slam/improved_proposal.hpp"
#include "botlab/slam/loop_closure.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/slam/particle_filter.hpp"
#include "botlab/slam/pose_graph.hpp"
#include "botlab/common/random.hpp"
#include "botlab/slam/scan_matcher.hpp"
#include "botlab/slam/scan_projection.hpp"
#include "botlab/slam/sensor_model.hpp"
#include "botlab/slam/slam_core.hpp"
#include "botlab/slam/world_model.hpp"
#include "tests/support/segment_world.hpp"

namespace {

namespace slam = botlab::slam;
using benchmark::Counter;
using botlab::CellIndex;
using botlab::CellOdds;
using botlab::kPi;
using botlab::OccupancyGrid;
using botlab::Point2;
using botlab::Pose2;

constexpr double kCellM = 0.05;
constexpr double kMaxRangeM = 10.0;
constexpr int kRaysPerScan = 360;
constexpr double kRangeNoiseM = 0.01;
constexpr uint64_t kSeed = 11;
constexpr double kOfficeHalfM = 4.8;  // the office is [-4.8, 4.8] m squared
constexpr CellOdds kDrawnOdds = 100;  // log-odds of walls (+) and floor (-) drawn into a grid

// Keeps a result alive for the optimiser through the read-only overload of DoNotOptimize: its
// read-write overload corrupts doubles with GCC (google/benchmark issue 903, GCC bug 92597).
template <class T>
void keep(const T& value) {
  benchmark::DoNotOptimize(value);
}

// ---- The synthetic world -----------------------------------------------------------------------

// Segments, boxes and the exact ray cast: tests/support/segment_world.hpp.
using botlab::test::add_box;
using botlab::test::cast_ray;
using botlab::test::Segment;

// A straight wall from a to b (axis-aligned) with a doorway of `door_m` starting `door_at_m`
// from a.
void add_wall_with_door(std::vector<Segment>& walls, Point2 a, Point2 b, double door_at_m, double door_m) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length;
  walls.push_back({a, {a.x + ux * door_at_m, a.y + uy * door_at_m}});
  walls.push_back({{a.x + ux * (door_at_m + door_m), a.y + uy * (door_at_m + door_m)}, b});
}

// The office: a closed outer wall, a corridor along y in [-1.6, 0.6] between two rows of rooms
// with doorways, pillars in the corridor's walls and furniture in the rooms, the furniture's
// places jittered by a seeded draw (no two stretches of corridor look alike).
std::vector<Segment> office_walls(uint64_t seed) {
  botlab::Rng rng(seed);
  std::vector<Segment> walls;
  add_box(walls, {-kOfficeHalfM, -kOfficeHalfM}, {kOfficeHalfM, kOfficeHalfM});
  // The corridor's walls, each with two doorways.
  add_wall_with_door(walls, {-kOfficeHalfM, 0.6}, {-0.5, 0.6}, 1.3, 0.9);
  add_wall_with_door(walls, {-0.5, 0.6}, {kOfficeHalfM, 0.6}, 2.6, 0.9);
  add_wall_with_door(walls, {-kOfficeHalfM, -1.6}, {1.0, -1.6}, 3.1, 0.9);
  add_wall_with_door(walls, {1.0, -1.6}, {kOfficeHalfM, -1.6}, 1.2, 0.9);
  // Room partitions.
  walls.push_back({{-0.5, 0.6}, {-0.5, kOfficeHalfM}});
  walls.push_back({{2.2, 0.6}, {2.2, kOfficeHalfM}});
  walls.push_back({{1.0, -1.6}, {1.0, -kOfficeHalfM}});
  walls.push_back({{-2.6, -1.6}, {-2.6, -kOfficeHalfM}});
  // Furniture: desks and cabinets in the rooms, at seeded places around nominal ones.
  const double furniture[][4] = {// centre x, y, half sizes
                                 {-3.4, 3.2, 0.6, 0.35}, {-1.6, 2.0, 0.3, 0.3},  {0.6, 3.6, 0.7, 0.3},
                                 {1.4, 1.6, 0.25, 0.25}, {3.5, 3.0, 0.4, 0.8},   {-3.8, -3.4, 0.4, 0.6},
                                 {-1.0, -3.2, 0.6, 0.3}, {2.6, -3.6, 0.8, 0.35}, {3.9, -2.4, 0.3, 0.3},
                                 {-0.2, -2.4, 0.2, 0.2}};
  for (const auto& f : furniture) {
    const double cx = f[0] + rng.uniform(-0.15, 0.15), cy = f[1] + rng.uniform(-0.15, 0.15);
    add_box(walls, {cx - f[2], cy - f[3]}, {cx + f[2], cy + f[3]});
  }
  // Pillars along the corridor's walls.
  for (double x = -4.0; x < 4.5; x += 2.1) {
    const double px = x + rng.uniform(-0.3, 0.3);
    const double py = (static_cast<int>(std::lround(x * 10.0)) % 2 == 0) ? 0.45 : -1.45;
    add_box(walls, {px - 0.15, py - 0.15}, {px + 0.15, py + 0.15});
  }
  return walls;
}

// The building around the office on a map of `cells` x `cells`: 6 m rooms on a lattice, each with
// a doorway and a pillar at seeded places, wherever a room lies inside the map and clear of the
// office.
std::vector<Segment> building_walls(int cells, uint64_t seed) {
  botlab::Rng rng(seed);
  std::vector<Segment> walls;
  const double half = 0.5 * cells * kCellM - 0.2;
  constexpr double kRoomM = 6.0;
  const int n = static_cast<int>(std::floor(half / kRoomM));
  for (int j = -n; j < n; ++j) {
    for (int i = -n; i < n; ++i) {
      const Point2 lo{i * kRoomM, j * kRoomM}, hi{(i + 1) * kRoomM, (j + 1) * kRoomM};
      const bool clear_of_office = lo.x > kOfficeHalfM + 0.2 || hi.x < -kOfficeHalfM - 0.2 ||
                                   lo.y > kOfficeHalfM + 0.2 || hi.y < -kOfficeHalfM - 0.2;
      if (!clear_of_office) continue;
      add_wall_with_door(walls, lo, {hi.x, lo.y}, rng.uniform(0.5, 4.5), 1.0);
      walls.push_back({{hi.x, lo.y}, hi});
      walls.push_back({hi, {lo.x, hi.y}});
      walls.push_back({{lo.x, hi.y}, lo});
      const double px = rng.uniform(lo.x + 1.0, hi.x - 1.0), py = rng.uniform(lo.y + 1.0, hi.y - 1.0);
      add_box(walls, {px - 0.2, py - 0.2}, {px + 0.2, py + 0.2});
    }
  }
  return walls;
}

// A scan at `truth` in the robot frame (lidar at the robot's centre): kRaysPerScan rays over a
// full turn, noisy ranges; rays shorter than 0.12 m or beyond the maximum range are dropped.
slam::ProjectedScan scan_at(const std::vector<Segment>& walls, const Pose2& truth, botlab::Rng& rng) {
  slam::ProjectedScan scan;
  for (int i = 0; i < kRaysPerScan; ++i) {
    const double a = 2.0 * kPi * i / kRaysPerScan;
    const double exact = cast_ray(walls, {truth.x, truth.y}, truth.theta + a);
    if (exact == 0.0) continue;
    const double r = exact + rng.gaussian(kRangeNoiseM);
    if (!(r > 0.12) || r > kMaxRangeM) continue;
    scan.rays.push_back({{0.0, 0.0}, {r * std::cos(a), r * std::sin(a)}, true});
  }
  return scan;
}

// The robot's k-th pose along the office corridor (0.3 m apart, heading wavering).
Pose2 corridor_pose(int k) { return {-3.6 + 0.3 * k, -0.5 + 0.1 * std::sin(0.7 * k), 0.08 * std::sin(1.3 * k)}; }

// An N x N grid of 5 cm cells centred on the origin, unknown everywhere.
OccupancyGrid empty_grid(int cells) {
  const double half_m = 0.5 * cells * kCellM;
  return OccupancyGrid(cells, cells, kCellM, {-half_m, -half_m});
}

// Draws segments into the grid: every cell a segment passes through gets `odds`.
void draw_walls(OccupancyGrid& grid, const std::vector<Segment>& walls, CellOdds odds) {
  for (const Segment& s : walls) {
    const double length = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    const int steps = static_cast<int>(std::ceil(length / (0.25 * kCellM))) + 1;
    for (int i = 0; i <= steps; ++i) {
      const double f = static_cast<double>(i) / steps;
      grid.set_log_odds(grid.world_to_cell({s.a.x + f * (s.b.x - s.a.x), s.a.y + f * (s.b.y - s.a.y)}), odds);
    }
  }
}

// The building map of an N x N grid: floor everywhere, the building's walls, and the office
// either drawn (its walls and floor) or left unknown for scans to map.
OccupancyGrid draw_building_map(int cells, bool draw_office) {
  OccupancyGrid grid = empty_grid(cells);
  std::fill(grid.mutable_cells().begin(), grid.mutable_cells().end(), static_cast<CellOdds>(-kDrawnOdds));
  draw_walls(grid, building_walls(cells, kSeed + 1), kDrawnOdds);
  const CellIndex lo = grid.world_to_cell({-kOfficeHalfM - 0.1, -kOfficeHalfM - 0.1});
  const CellIndex hi = grid.world_to_cell({kOfficeHalfM + 0.1, kOfficeHalfM + 0.1});
  for (int y = lo.y; y <= hi.y; ++y) {
    for (int x = lo.x; x <= hi.x; ++x) grid.set_log_odds({x, y}, 0);
  }
  if (draw_office) {
    const CellIndex in_lo = grid.world_to_cell({-kOfficeHalfM, -kOfficeHalfM});
    const CellIndex in_hi = grid.world_to_cell({kOfficeHalfM, kOfficeHalfM});
    for (int y = in_lo.y; y <= in_hi.y; ++y) {
      for (int x = in_lo.x; x <= in_hi.x; ++x) grid.set_log_odds({x, y}, static_cast<CellOdds>(-kDrawnOdds));
    }
    draw_walls(grid, office_walls(kSeed), kDrawnOdds);
  }
  return grid;
}

// The same, made once per argument (google benchmark calls a benchmark several times).
const OccupancyGrid& building_map(int cells, bool draw_office) {
  static std::map<std::pair<int, bool>, OccupancyGrid> made;
  auto it = made.find({cells, draw_office});
  if (it == made.end()) {
    it = made.emplace(std::make_pair(cells, draw_office), draw_building_map(cells, draw_office)).first;
  }
  return it->second;
}

const std::vector<Segment>& office() {
  static const std::vector<Segment> walls = office_walls(kSeed);
  return walls;
}

// Scans along the corridor, the k-th at corridor_pose(k), robot frame (seeded noise).
const std::vector<slam::ProjectedScan>& corridor_scans() {
  static const std::vector<slam::ProjectedScan> scans = [] {
    botlab::Rng rng(kSeed + 2);
    std::vector<slam::ProjectedScan> out;
    for (int k = 0; k < 24; ++k) out.push_back(scan_at(office(), corridor_pose(k), rng));
    return out;
  }();
  return scans;
}

slam::SensorModelOptions sensor_options(bool faces = false) {
  slam::SensorModelOptions o;
  o.z_max_m = kMaxRangeM;
  if (faces) o.field = slam::LikelihoodFieldKind::kObservedFaces;
  return o;
}

// An N x N building map whose office the first `scans` corridor scans mapped (at their true
// poses), with the front end's mapper rules; the rest drawn.
const OccupancyGrid& mapped_office(int cells, int scans) {
  static std::map<std::pair<int, int>, OccupancyGrid> made;
  auto it = made.find({cells, scans});
  if (it == made.end()) {
    OccupancyGrid grid = building_map(cells, false);
    slam::OccupancyMapper mapper;
    for (int k = 0; k < scans; ++k) {
      mapper.update(grid, slam::transform_scan(corridor_scans()[k], corridor_pose(k)).rays);
    }
    it = made.emplace(std::make_pair(cells, scans), std::move(grid)).first;
  }
  return it->second;
}

const std::vector<int64_t> kMapSizes = {200, 800, 1600};

// ---- Mapping ----------------------------------------------------------------------------------

void BM_MapperUpdate(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  OccupancyGrid grid = building_map(cells, false);
  std::vector<std::vector<slam::ScanRay>> world_scans;
  for (int k = 0; k < 16; ++k) world_scans.push_back(slam::transform_scan(corridor_scans()[k], corridor_pose(k)).rays);
  slam::OccupancyMapper mapper;
  for (const auto& rays : world_scans) mapper.update(grid, rays);  // sizes the mapper's per-cell buffer
  std::size_t k = 0;
  uint64_t rays = 0, touched = 0;
  for (auto _ : state) {
    const std::vector<slam::ScanRay>& scan = world_scans[k++ % world_scans.size()];
    const slam::MapUpdateStats stats = mapper.update(grid, scan);
    keep(stats.cells_hit);
    rays += scan.size();
    touched += stats.cells_hit + stats.cells_missed;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["map_cells"] = static_cast<double>(grid.num_cells());
  state.counters["rays"] = Counter(static_cast<double>(rays), Counter::kAvgIterations);
  state.counters["cells_touched"] = Counter(static_cast<double>(touched), Counter::kAvgIterations);
}
BENCHMARK(BM_MapperUpdate)
    ->ArgName("cells")
    ->ArgsProduct({kMapSizes})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

// ---- Likelihood field ---------------------------------------------------------------------------

std::size_t obstacle_cells(const OccupancyGrid& grid, int min_log_odds) {
  std::size_t n = 0;
  for (const CellOdds v : grid.cells()) n += v >= min_log_odds;
  return n;
}

void BM_LikelihoodFieldRebuild(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  const OccupancyGrid grid = building_map(cells, true);
  slam::LikelihoodField field(sensor_options(state.range(1) == 1));
  for (auto _ : state) {
    field.rebuild(grid);
    keep(field.far_log_likelihood());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["map_cells"] = static_cast<double>(grid.num_cells());
  state.counters["obstacle_cells"] = static_cast<double>(obstacle_cells(grid, sensor_options().occupied_min_log_odds));
}
BENCHMARK(BM_LikelihoodFieldRebuild)
    ->ArgNames({"cells", "faces"})
    ->ArgsProduct({kMapSizes, {0, 1}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// The update tiles whose samples the change from map a to map b moves: the cells whose obstacle
// state changed (cell-centres field) or the corners that went on or off an observed face.
std::size_t touched_tiles(const OccupancyGrid& a, const OccupancyGrid& b, const std::vector<CellIndex>& flips,
                          bool faces) {
  const int min_odds = sensor_options().occupied_min_log_odds;
  auto on_face = [&](const OccupancyGrid& m, int x, int y) {
    bool occupied = false, free = false;
    for (int cy = y - 1; cy <= y; ++cy) {
      for (int cx = x - 1; cx <= x; ++cx) {
        occupied |= m.log_odds({cx, cy}) >= min_odds;  // outside the grid: unknown
        free |= m.log_odds({cx, cy}) < 0;
      }
    }
    return occupied && free;
  };
  constexpr int kTile = slam::LikelihoodField::kUpdateTileCells;
  std::set<std::pair<int, int>> tiles;
  for (const CellIndex& c : flips) {
    if (!faces) {
      if ((a.log_odds(c) >= min_odds) != (b.log_odds(c) >= min_odds)) tiles.insert({c.x / kTile, c.y / kTile});
      continue;
    }
    for (int y = c.y; y <= c.y + 1; ++y) {
      for (int x = c.x; x <= c.x + 1; ++x) {
        if (on_face(a, x, y) != on_face(b, x, y)) tiles.insert({x / kTile, y / kTile});
      }
    }
  }
  return tiles.size();
}

void BM_LikelihoodFieldUpdate(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  const int before = static_cast<int>(state.range(1));
  const bool faces = state.range(2) == 1;
  // Map A: the office mapped by `before` scans; map B: A and the next scan. The update is timed
  // alternately A -> B and B -> A over the same flipped cells (both are one scan's change).
  const OccupancyGrid map_a = mapped_office(cells, before);
  OccupancyGrid map_b = map_a;
  slam::OccupancyMapperOptions mapper_options;
  mapper_options.obstacle_min_log_odds = sensor_options().occupied_min_log_odds;
  slam::OccupancyMapper mapper(mapper_options);
  const std::vector<CellIndex> flips =
      mapper.update(map_b, slam::transform_scan(corridor_scans()[before], corridor_pose(before)).rays).state_flips;
  const int min_odds = sensor_options().occupied_min_log_odds;
  std::size_t obstacle_flips = 0;
  for (const CellIndex& c : flips) obstacle_flips += (map_a.log_odds(c) >= min_odds) != (map_b.log_odds(c) >= min_odds);
  slam::LikelihoodField field(sensor_options(faces));
  field.rebuild(map_a);
  bool at_b = false;
  int64_t rebuilt = 0, unchanged = 0;
  for (auto _ : state) {
    at_b = !at_b;
    const slam::LikelihoodField::Update u = field.update(at_b ? map_b : map_a, flips);
    rebuilt += u == slam::LikelihoodField::Update::kRebuilt;
    unchanged += u == slam::LikelihoodField::Update::kUnchanged;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["map_cells"] = static_cast<double>(map_a.num_cells());
  state.counters["flips"] = static_cast<double>(flips.size());
  state.counters["obstacle_flips"] = static_cast<double>(obstacle_flips);
  state.counters["tiles"] = static_cast<double>(touched_tiles(map_a, map_b, flips, faces));
  state.counters["full_rebuilds"] = Counter(static_cast<double>(rebuilt), Counter::kAvgIterations);
  state.counters["unchanged"] = Counter(static_cast<double>(unchanged), Counter::kAvgIterations);
}
BENCHMARK(BM_LikelihoodFieldUpdate)
    ->ArgNames({"cells", "scans_before", "faces"})
    ->ArgsProduct({kMapSizes, {0, 8}, {0, 1}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

// ---- Scan matching ------------------------------------------------------------------------------

// The mapped office (the first 16 corridor scans) on an N x N map and its field, and a fresh
// scan between two of the mapped poses.
struct MatchScene {
  OccupancyGrid map;
  slam::LikelihoodField field{sensor_options()};
  Pose2 truth;
  std::vector<Point2> endpoints;
};

const MatchScene& match_scene(int cells) {
  static std::map<int, std::unique_ptr<MatchScene>> made;
  std::unique_ptr<MatchScene>& scene = made[cells];
  if (!scene) {
    scene = std::make_unique<MatchScene>();
    scene->map = mapped_office(cells, 16);
    scene->field.rebuild(scene->map);
    scene->truth = interpolate(corridor_pose(6), corridor_pose(7), 0.5);
    botlab::Rng rng(kSeed + 3);
    scene->endpoints = slam::SensorModel(sensor_options()).select_endpoints(scan_at(office(), scene->truth, rng));
  }
  return *scene;
}

void BM_ScanMatch(benchmark::State& state) {
  const bool loop_window = state.range(0) == 1;
  const MatchScene& scene = match_scene(static_cast<int>(state.range(1)));
  slam::ScanMatcherOptions options;
  slam::ScanMatchWindow window{0.3, 0.1};
  Pose2 guess = scene.truth.compose({0.12, -0.09, 0.04});
  if (loop_window) {  // as LoopClosingBackend raises its matcher's limits
    window = {1.5, 0.3};
    options.max_window_xy_m = 1.5;
    options.max_window_theta_rad = 0.3;
    guess = scene.truth.compose({0.8, -0.6, 0.15});
  }
  const slam::ScanMatcher matcher(options);
  slam::ScanMatchResult result;
  for (auto _ : state) {
    result = matcher.match(scene.field, scene.endpoints, guess, window);
    keep(result.pose.x);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["map_cells"] = static_cast<double>(scene.map.num_cells());
  state.counters["endpoints"] = static_cast<double>(result.endpoints);
  state.counters["candidates"] = static_cast<double>(result.candidates);
  state.counters["error_mm"] = 1000.0 * std::hypot(result.pose.x - scene.truth.x, result.pose.y - scene.truth.y);
  state.counters["usable"] = result.usable ? 1.0 : 0.0;
}
BENCHMARK(BM_ScanMatch)
    ->ArgNames({"loop_window", "cells"})
    ->ArgsProduct({{0, 1}, {200, 1600}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// ---- Loop closure -------------------------------------------------------------------------------

// A corridor ring, 2 m wide: outer walls 20 m x 12 m, an inner block 16 m x 8 m, pillars at
// seeded places along the walls so that no stretch looks like another.
std::vector<Segment> ring_walls(uint64_t seed) {
  botlab::Rng rng(seed);
  std::vector<Segment> walls;
  add_box(walls, {-10.0, -6.0}, {10.0, 6.0});
  add_box(walls, {-8.0, -4.0}, {8.0, 4.0});
  for (int i = 0; i < 14; ++i) {
    // Along the outer wall's inside, or the inner block's outside, at a random place.
    const double t = rng.uniform(0.0, 1.0);
    const bool outer = rng.uniform01() < 0.5;
    const double w = outer ? 9.6 : 8.4, h = outer ? 5.6 : 4.4;
    const double perimeter = 4.0 * (w + h), s = t * perimeter;
    Point2 c;
    if (s < 2 * w) {
      c = {-w + s, -h};
    } else if (s < 2 * w + 2 * h) {
      c = {w, -h + (s - 2 * w)};
    } else if (s < 4 * w + 2 * h) {
      c = {w - (s - 2 * w - 2 * h), h};
    } else {
      c = {-w, h - (s - 4 * w - 2 * h)};
    }
    add_box(walls, {c.x - 0.2, c.y - 0.2}, {c.x + 0.2, c.y + 0.2});
  }
  return walls;
}

// The ring's centre line (18 m x 10 m) counter-clockwise from (0, -5), a pose every step_m,
// heading along the path, for `total_m` of travel.
std::vector<Pose2> ring_path(double step_m, double total_m) {
  const Point2 corners[] = {{9.0, -5.0}, {9.0, 5.0}, {-9.0, 5.0}, {-9.0, -5.0}, {0.0, -5.0}};
  std::vector<Pose2> path;
  Point2 at{0.0, -5.0};
  double travelled = 0.0;
  while (travelled < total_m) {
    for (const Point2& c : corners) {
      const double heading = std::atan2(c.y - at.y, c.x - at.x);
      while (std::hypot(c.x - at.x, c.y - at.y) > 1e-9 && travelled < total_m) {
        const double d = std::min(step_m, std::hypot(c.x - at.x, c.y - at.y));
        at = {at.x + d * std::cos(heading), at.y + d * std::sin(heading)};
        travelled += d;
        path.push_back({at.x, at.y, heading});
      }
    }
  }
  return path;
}

// The front end's poses: each step's true motion 1 % long and turned 0.0006 rad (about 0.5 m
// and 4 degrees of drift after the 56 m lap).
std::vector<Pose2> drifted(const std::vector<Pose2>& truth) {
  std::vector<Pose2> out{truth.front()};
  for (std::size_t k = 1; k < truth.size(); ++k) {
    Pose2 motion = truth[k - 1].between(truth[k]);
    motion.x *= 1.01;
    motion.theta += 0.0006;
    out.push_back(out.back().compose(motion));
  }
  return out;
}

// What one call of the return did: searched for a closure without finding one, closed the loop
// (search, optimisation), or neither (a scan riding on its node, a node without a search).
enum class CallKind { kOther, kSearch, kClose };

// The ring run: the back end after one lap (56 m), and the scans of the next 20 m past the start,
// where it finds its closures; the kind of each call of the return, from one run (the run is
// deterministic, so every copy of the back end does the same).
struct LoopScene {
  explicit LoopScene(const slam::LoopClosureOptions& options)
      : after_lap(options, slam::OccupancyMapperOptions{}, sensor_options()) {}
  slam::LoopClosingBackend after_lap;
  Pose2 correction_after_lap;
  std::vector<Pose2> front_end;
  std::vector<slam::ProjectedScan> scans;
  std::vector<std::vector<Point2>> endpoints;
  std::size_t lap_end = 0;                               // the first scan of the return
  std::vector<CallKind> kinds;                           // per scan of the return
  std::optional<slam::LoopClosingBackend> after_return;  // the back end at the end of the run
};

CallKind kind_of(const slam::LoopClosingBackend::Result& r, const slam::LoopClosureCounters& before,
                 const slam::LoopClosureCounters& after) {
  if (r.closed_loop) return CallKind::kClose;
  return after.searches > before.searches ? CallKind::kSearch : CallKind::kOther;
}

LoopScene make_loop_scene(const slam::LoopClosureOptions& options) {
  LoopScene s(options);
  const std::vector<Segment> walls = ring_walls(kSeed + 4);
  const std::vector<Pose2> truth = ring_path(0.5, 56.0 + 20.0);
  s.front_end = drifted(truth);
  botlab::Rng rng(kSeed + 5);
  const slam::SensorModel model(sensor_options());
  for (const Pose2& p : truth) {
    s.scans.push_back(scan_at(walls, p, rng));
    s.endpoints.push_back(model.select_endpoints(s.scans.back()));
  }
  s.lap_end = static_cast<std::size_t>(56.0 / 0.5);
  for (std::size_t k = 0; k < s.lap_end; ++k) {
    const auto r = s.after_lap.add_scan(s.correction_after_lap.compose(s.front_end[k]), s.scans[k], s.endpoints[k],
                                        std::nullopt, std::nullopt);
    if (r.correction) s.correction_after_lap = r.correction->compose(s.correction_after_lap);
  }
  slam::LoopClosingBackend backend = s.after_lap;
  Pose2 correction = s.correction_after_lap;
  for (std::size_t k = s.lap_end; k < s.scans.size(); ++k) {
    const slam::LoopClosureCounters before = backend.counters();
    const auto r =
        backend.add_scan(correction.compose(s.front_end[k]), s.scans[k], s.endpoints[k], std::nullopt, std::nullopt);
    if (r.correction) correction = r.correction->compose(correction);
    s.kinds.push_back(kind_of(r, before, backend.counters()));
  }
  s.after_return = std::move(backend);
  return s;
}

// The default back end, which closes the loop on the return.
const LoopScene& closing_loop_scene() {
  static const LoopScene scene = make_loop_scene(slam::LoopClosureOptions{});
  return scene;
}

// A back end that searches as the default one does but whose verification refuses every match
// (max_xy_std_m 1 nm): each search of the return tries its candidates and finds no closure.
const LoopScene& searching_loop_scene() {
  static const LoopScene scene = [] {
    slam::LoopClosureOptions options;
    options.max_xy_std_m = 1e-9;
    return make_loop_scene(options);
  }();
  return scene;
}

void BM_LoopClosure(benchmark::State& state) {
  const CallKind timed = state.range(0) == 1 ? CallKind::kClose : CallKind::kSearch;
  const LoopScene& scene = timed == CallKind::kClose ? closing_loop_scene() : searching_loop_scene();
  int64_t calls = 0;
  slam::LoopClosureCounters work{};  // summed over the timed calls
  for (auto _ : state) {
    state.PauseTiming();
    slam::LoopClosingBackend backend = scene.after_lap;
    Pose2 correction = scene.correction_after_lap;
    for (std::size_t k = scene.lap_end; k < scene.scans.size(); ++k) {
      const CallKind expected = scene.kinds[k - scene.lap_end];
      const slam::LoopClosureCounters before = backend.counters();
      if (expected == timed) state.ResumeTiming();
      const auto r = backend.add_scan(correction.compose(scene.front_end[k]), scene.scans[k], scene.endpoints[k],
                                      std::nullopt, std::nullopt);
      if (expected == timed) state.PauseTiming();
      if (r.correction) correction = r.correction->compose(correction);
      const slam::LoopClosureCounters& after = backend.counters();
      if (kind_of(r, before, after) != expected) {
        state.SkipWithError("the back end did not repeat its first run");
        break;
      }
      if (expected != timed) continue;
      ++calls;
      work.searches += after.searches - before.searches;
      work.candidates_tried += after.candidates_tried - before.candidates_tried;
      work.submaps_drawn += after.submaps_drawn - before.submaps_drawn;
      work.submaps_reused += after.submaps_reused - before.submaps_reused;
      work.closures += after.closures - before.closures;
      work.optimizations += after.optimizations - before.optimizations;
    }
    state.ResumeTiming();
  }
  const auto per_call = [&](std::size_t n) {
    return calls > 0 ? static_cast<double>(n) / static_cast<double>(calls) : 0.0;
  };
  state.SetItemsProcessed(calls);
  state.counters["calls"] = Counter(static_cast<double>(calls), Counter::kAvgIterations);
  state.counters["candidates"] = per_call(work.candidates_tried);
  state.counters["submaps_drawn"] = per_call(work.submaps_drawn);
  state.counters["submaps_reused"] = per_call(work.submaps_reused);
  state.counters["optimizations"] = per_call(work.optimizations);
}
BENCHMARK(BM_LoopClosure)->ArgName("closing")->Arg(0)->Arg(1)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// The map redrawn from the optimised graph after the closures (every scan of the run, lap and
// return), into an N x N map (as SlamCore redraws its map, which it then rebuilds the field of:
// BM_LikelihoodFieldRebuild).
void BM_LoopClosureRedraw(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  const LoopScene& scene = closing_loop_scene();
  OccupancyGrid map = empty_grid(cells);
  for (auto _ : state) {
    scene.after_return->redraw(map, cells);
    keep(map.cells().front());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["map_cells"] = static_cast<double>(map.num_cells());
  state.counters["scans"] = static_cast<double>(scene.after_return->scan_poses().size());
  state.counters["closures"] = static_cast<double>(scene.after_return->counters().closures);
}
BENCHMARK(BM_LoopClosureRedraw)
    ->ArgName("cells")
    ->Arg(800)
    ->Arg(1600)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// ---- Pose graph ---------------------------------------------------------------------------------

// A chain of `nodes` nodes 0.3 m apart around the ring's 18 m x 10 m centre line (lap after
// lap), each sequential edge the true motion plus seeded noise (1 cm, 0.005 rad), the nodes at
// the dead-reckoned poses, and every 100th node from the 200th on closed to the nearest node at
// least half a lap older (noise 2 cm, 0.01 rad): the graph a back end optimises after a closure.
slam::PoseGraph chain_graph(int nodes, uint64_t seed) {
  botlab::Rng rng(seed);
  std::vector<Pose2> truth = ring_path(0.3, 0.3 * (nodes + 10));
  truth.resize(static_cast<std::size_t>(nodes));
  slam::PoseGraph graph;
  graph.add_node(truth[0]);
  const double xy = 0.01, th = 0.005;
  const Eigen::Matrix3d odometry_info = Eigen::Vector3d(1 / (xy * xy), 1 / (xy * xy), 1 / (th * th)).asDiagonal();
  for (int k = 1; k < nodes; ++k) {
    Pose2 z = truth[k - 1].between(truth[k]);
    z = {z.x + rng.gaussian(xy), z.y + rng.gaussian(xy), z.theta + rng.gaussian(th)};
    graph.add_node(graph.pose(k - 1).compose(z));
    graph.add_edge({static_cast<std::size_t>(k - 1), static_cast<std::size_t>(k), z, odometry_info, false});
  }
  const double lxy = 0.02, lth = 0.01;
  const Eigen::Matrix3d loop_info = Eigen::Vector3d(1 / (lxy * lxy), 1 / (lxy * lxy), 1 / (lth * lth)).asDiagonal();
  const int lap_nodes = static_cast<int>(std::lround(56.0 / 0.3));
  for (int k = 200; k < nodes; k += 100) {
    int best = -1;
    double best_d = 0.5;
    for (int j = 0; j + lap_nodes / 2 <= k; ++j) {
      const double d = distance(truth[j], truth[k]);
      if (d < best_d) best_d = d, best = j;
    }
    if (best < 0) continue;
    Pose2 z = truth[best].between(truth[k]);
    z = {z.x + rng.gaussian(lxy), z.y + rng.gaussian(lxy), z.theta + rng.gaussian(lth)};
    graph.add_edge({static_cast<std::size_t>(best), static_cast<std::size_t>(k), z, loop_info, true});
  }
  return graph;
}

void BM_PoseGraphOptimize(benchmark::State& state) {
  const slam::PoseGraph initial = chain_graph(static_cast<int>(state.range(0)), kSeed + 6);
  slam::PoseGraphSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    slam::PoseGraph graph = initial;
    state.ResumeTiming();
    summary = graph.optimize();
    keep(summary.final_cost);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["nodes"] = static_cast<double>(initial.size());
  state.counters["edges"] = static_cast<double>(initial.edges().size());
  state.counters["closures"] = static_cast<double>(initial.loop_closures());
  state.counters["iterations"] = summary.iterations;
  state.counters["cost_before"] = summary.initial_cost;
  state.counters["cost_after"] = summary.final_cost;
}
BENCHMARK(BM_PoseGraphOptimize)
    ->ArgName("nodes")
    ->Arg(500)
    ->Arg(2000)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// ---- Particle filter and the scan-matched proposal -------------------------------------------------

slam::ParticleFilterOptions filter_options(int particles, int threads) {
  slam::ParticleFilterOptions o;
  o.num_particles = particles;
  o.num_threads = threads;
  return o;
}

void BM_ParticleFilterPredict(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  slam::ParticleFilter filter(filter_options(particles, 1), kSeed + 7);
  filter.initialize_gaussian(corridor_pose(6), 0.05, 0.05, 0.02);
  const slam::OdometryActionModel action;
  const slam::OdometryMotion motion{0.02, 0.3, -0.01};  // one corridor step
  for (auto _ : state) {
    filter.predict(motion, action);
    keep(filter.particles().front().pose.x);
  }
  state.SetItemsProcessed(state.iterations() * particles);
}
BENCHMARK(BM_ParticleFilterPredict)
    ->ArgName("particles")
    ->Arg(1000)
    ->Arg(10000)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

void BM_ParticleFilterUpdate(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const MatchScene& scene = match_scene(800);
  const slam::SensorModel sensor(sensor_options());
  slam::ParticleFilter filter(filter_options(particles, static_cast<int>(state.range(1))), kSeed + 8);
  const double normalizer = sensor.options().log_likelihood_scale * static_cast<double>(scene.endpoints.size());
  int64_t resampled = 0;
  for (auto _ : state) {
    state.PauseTiming();
    filter.initialize_gaussian(scene.truth, 0.05, 0.05, 0.02);  // a predicted cloud around the truth
    state.ResumeTiming();
    const auto result = filter.update(
        [&](const Pose2& pose) { return sensor.log_weight(scene.field, scene.endpoints, pose); }, normalizer, nullptr);
    resampled += result.resampled;
  }
  state.SetItemsProcessed(state.iterations() * particles);
  state.counters["endpoints"] = static_cast<double>(scene.endpoints.size());
  state.counters["resampled"] = Counter(static_cast<double>(resampled), Counter::kAvgIterations);
}
BENCHMARK(BM_ParticleFilterUpdate)
    ->ArgNames({"particles", "threads"})
    ->ArgsProduct({{1000, 10000}, {1, 0}})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

void BM_ImprovedProposal(benchmark::State& state) {
  const int particles = static_cast<int>(state.range(0));
  const MatchScene& scene = match_scene(800);
  slam::ParticleFilter filter(filter_options(particles, 1), kSeed + 9);
  filter.initialize_gaussian(scene.truth.compose({0.05, 0.03, 0.01}), 0.08, 0.08, 0.03);
  const std::vector<slam::Particle> predicted = filter.particles();
  const slam::ScanMatchResult match =
      slam::ScanMatcher().match(scene.field, scene.endpoints, scene.truth.compose({0.05, 0.03, 0.01}), {0.3, 0.1});
  std::vector<slam::Particle> moved(predicted.size());
  double sum = 0.0;
  for (auto _ : state) {
    const slam::PoseGaussian prior = slam::particle_moments(predicted, 0.02, 0.01);
    const slam::ScanMatchedProposal proposal(prior, match.pose, match.covariance);
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      moved[i].pose = proposal.move(predicted[i].pose);
      sum += proposal.log_weight_correction(moved[i].pose);
    }
    keep(sum);
  }
  state.SetItemsProcessed(state.iterations() * particles);
  state.counters["match_usable"] = match.usable ? 1.0 : 0.0;
}
BENCHMARK(BM_ImprovedProposal)
    ->ArgName("particles")
    ->Arg(1000)
    ->Arg(10000)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMicrosecond);

// ---- The whole front end, per scan ---------------------------------------------------------------

// One input of a synthetic run through SlamCore: a scan or an odometry pose.
struct CoreInput {
  bool is_scan = false;
  slam::LidarScan scan;
  botlab::StampedPose2 odometry;
};

// The corridor scans as a lidar gives them (BotLab's clockwise angles, every ray timed at the scan
// instant) at 5 Hz, and exact odometry every 20 ms between them: 24 scans 0.3 m apart.
const std::vector<CoreInput>& core_inputs() {
  static const std::vector<CoreInput> inputs = [] {
    std::vector<CoreInput> out;
    botlab::Rng rng(kSeed + 10);
    constexpr botlab::TimestampUs kScanPeriodUs = 200000, kOdometryPeriodUs = 20000, kStartUs = 1000000;
    const int scans = static_cast<int>(corridor_scans().size());
    for (int k = 0; k < scans; ++k) {
      const botlab::TimestampUs t = kStartUs + k * kScanPeriodUs;
      for (botlab::TimestampUs dt = k == 0 ? 0 : kOdometryPeriodUs - kScanPeriodUs; dt <= 0; dt += kOdometryPeriodUs) {
        const double f = 1.0 + static_cast<double>(dt) / kScanPeriodUs;  // between scans k - 1 and k
        const Pose2 pose = k == 0 ? corridor_pose(0) : interpolate(corridor_pose(k - 1), corridor_pose(k), f);
        CoreInput odometry;
        odometry.odometry = {t + dt, pose};
        out.push_back(odometry);
      }
      CoreInput in;
      in.is_scan = true;
      in.scan.utime = t;
      in.scan.convention = slam::AngleConvention::kClockwise;
      const Pose2 truth = corridor_pose(k);
      for (int i = 0; i < kRaysPerScan; ++i) {
        const double a = 2.0 * kPi * i / kRaysPerScan;  // robot frame, counter-clockwise
        const double exact = cast_ray(office(), {truth.x, truth.y}, truth.theta + a);
        in.scan.ranges_m.push_back(exact == 0.0 ? 0.0f : static_cast<float>(exact + rng.gaussian(kRangeNoiseM)));
        in.scan.angles_rad.push_back(static_cast<float>(-a));
        in.scan.ray_times_us.push_back(t);
      }
      out.push_back(std::move(in));
    }
    CoreInput last;  // odometry after the last scan, so that it is paired
    last.odometry = {kStartUs + scans * kScanPeriodUs, corridor_pose(scans - 1)};
    out.push_back(last);
    return out;
  }();
  return inputs;
}

void BM_SlamCoreScan(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  slam::SlamOptions options;                                                         // full SLAM
  if (state.range(2) == 1) slam::assume_grid_world(options.mapper, options.sensor);  // the faces field
  options.map = {cells, cells, kCellM, {-0.5 * cells * kCellM, -0.5 * cells * kCellM}};
  options.initial_pose = corridor_pose(0);
  options.filter.num_particles = static_cast<int>(state.range(1));
  options.auto_max_range.enabled = false;
  options.scan.max_range_m = kMaxRangeM;
  options.sensor.z_max_m = kMaxRangeM;
  options.ray_timing.mode = slam::RayTimingOptions::Mode::kLogged;
  const std::vector<CoreInput>& inputs = core_inputs();
  uint64_t timed_scans = 0, matched = 0, rebuilds = 0, tile_updates = 0;
  Pose2 last_pose;
  for (auto _ : state) {
    state.PauseTiming();
    slam::SlamCore core(options);
    bool timing = false;
    for (const CoreInput& in : inputs) {
      // The first processed scan (the map's first field rebuild) stays out of the timing.
      const uint64_t before = core.counters().scans_processed;
      const std::vector<slam::ScanOutcome> out = in.is_scan ? core.add_scan(in.scan) : core.add_odometry(in.odometry);
      if (!out.empty()) last_pose = out.back().pose;
      if (!timing && core.counters().scans_processed > 0) {
        timing = true;
        timed_scans -= core.counters().scans_processed - before;
        state.ResumeTiming();
      }
    }
    const std::vector<slam::ScanOutcome> rest = core.finish();
    state.PauseTiming();
    if (!rest.empty()) last_pose = rest.back().pose;
    const slam::SlamCounters& c = core.counters();
    timed_scans += c.scans_processed;
    matched += c.scan_matches;
    rebuilds += c.field_rebuilds - 1;
    tile_updates += c.field_tile_updates;
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<int64_t>(timed_scans));
  const double n = static_cast<double>(state.iterations());
  state.counters["map_cells"] = static_cast<double>(cells) * cells;
  state.counters["scans"] = static_cast<double>(timed_scans) / n;
  state.counters["matched"] = static_cast<double>(matched) / n;
  state.counters["field_rebuilds"] = static_cast<double>(rebuilds) / n;
  state.counters["tile_updates"] = static_cast<double>(tile_updates) / n;
  const Pose2 end = corridor_pose(static_cast<int>(corridor_scans().size()) - 1);
  state.counters["end_error_mm"] = 1000.0 * std::hypot(last_pose.x - end.x, last_pose.y - end.y);
}
BENCHMARK(BM_SlamCoreScan)
    ->ArgNames({"cells", "particles", "grid_world"})
    ->ArgsProduct({kMapSizes, {1000}, {0, 1}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
