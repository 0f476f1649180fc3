// LikelihoodField::update against rebuild, for both field kinds: after random edits of every
// kind (obstacle and free flips, cells made unknown, the map's edges and corners, clusters and
// scattered cells, listed cells that did not change, repeats, cells outside the map) and after
// the mapper's own scans, the updated field equals the rebuilt one sample for sample.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/slam/occupancy_mapper.hpp"
#include "botlab/common/random.hpp"
#include "botlab/slam/sensor_model.hpp"

namespace botlab::slam {
namespace {

constexpr double kCell = 0.05;

uint32_t bits(float v) {
  uint32_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Every sample of two fields, bit for bit: the scored distance lattice (its border included),
// the log-likelihood at every lattice sample and the centre-to-centre clearance at every cell.
void expect_same_samples(const LikelihoodField& a, const LikelihoodField& b, const OccupancyGrid& map,
                         const std::string& where) {
  const LikelihoodField::Lattice la = a.distance_lattice(), lb = b.distance_lattice();
  ASSERT_EQ(la.cols, lb.cols) << where;
  ASSERT_EQ(la.rows, lb.rows) << where;
  ASSERT_EQ(la.offset, lb.offset) << where;
  for (int row = 0; row < la.rows; ++row) {
    for (int col = 0; col < la.cols; ++col) {
      const std::size_t i =
          static_cast<std::size_t>(row) * static_cast<std::size_t>(la.cols) + static_cast<std::size_t>(col);
      ASSERT_EQ(bits(la.values[i]), bits(lb.values[i])) << where << ": distance sample " << col << "," << row;
      const Point2 p{la.origin.x + (col - la.offset) * la.meters_per_cell,
                     la.origin.y + (row - la.offset) * la.meters_per_cell};
      ASSERT_EQ(a.log_likelihood_at(p), b.log_likelihood_at(p))
          << where << ": log-likelihood sample " << col << "," << row;
    }
  }
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const Point2 c = map.cell_center({x, y});
      ASSERT_EQ(a.distance_at(c), b.distance_at(c)) << where << ": clearance " << x << "," << y;
    }
  }
}

struct FieldCase {
  LikelihoodFieldKind kind;
  int occupied_min_log_odds;  // > 1: an unknown band [0, min) of positive log-odds too
  const char* name;
};

const FieldCase kCases[] = {{LikelihoodFieldKind::kCellCentres, 1, "centres"},
                            {LikelihoodFieldKind::kObservedFaces, 1, "faces"},
                            {LikelihoodFieldKind::kCellCentres, 4, "centres, min 4"},
                            {LikelihoodFieldKind::kObservedFaces, 4, "faces, min 4"}};

SensorModelOptions options_of(const FieldCase& c) {
  SensorModelOptions o;
  o.field = c.kind;
  o.occupied_min_log_odds = c.occupied_min_log_odds;
  return o;
}

// A log-odds value in state 0 (free), 1 (unknown) or 2 (obstacle) for an obstacle threshold.
CellOdds value_in_state(Rng& rng, int state, int occupied_min) {
  if (state == 0) return static_cast<CellOdds>(-1 - static_cast<int>(rng.below(40)));
  if (state == 1) return static_cast<CellOdds>(rng.below(static_cast<uint64_t>(occupied_min)));  // 0 .. min-1
  return static_cast<CellOdds>(occupied_min + static_cast<int>(rng.below(60)));
}

// A map in all three states: unknown around, free rooms, walls, speckle, not a multiple of the
// tile size in either direction.
OccupancyGrid random_map(Rng& rng, int occupied_min) {
  OccupancyGrid map(151, 97, kCell, {-2.0, -1.5});
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const bool room = x > 5 && x < 140 && y > 4 && y < 90;
      const bool wall = room && (x % 37 == 0 || y % 29 == 0);
      const double u = rng.uniform01();
      const int state = wall ? (u < 0.9 ? 2 : 0) : room ? (u < 0.02 ? 2 : u < 0.1 ? 1 : 0) : (u < 0.05 ? 2 : 1);
      map.set_log_odds({x, y}, value_in_state(rng, state, occupied_min));
    }
  }
  return map;
}

// A cell anywhere, or (a third of the time) on the map's edge or at a corner.
CellIndex random_cell(Rng& rng, const OccupancyGrid& map) {
  CellIndex c{static_cast<int>(rng.below(static_cast<uint64_t>(map.width()))),
              static_cast<int>(rng.below(static_cast<uint64_t>(map.height())))};
  switch (rng.below(6)) {
    case 0: c.x = rng.below(2) == 0 ? 0 : map.width() - 1; break;
    case 1: c.y = rng.below(2) == 0 ? 0 : map.height() - 1; break;
    default: break;
  }
  return c;
}

TEST(LikelihoodFieldUpdateProperty, EqualsRebuildAfterRandomEditsOfEveryKind) {
  for (const FieldCase& fc : kCases) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      Rng rng(seed);
      OccupancyGrid map = random_map(rng, fc.occupied_min_log_odds);
      LikelihoodField incremental(options_of(fc));
      incremental.rebuild(map);
      int by_tiles = 0;
      for (int round = 0; round < 25; ++round) {
        std::vector<CellIndex> changed;
        // A cluster (a scan's new stretch of wall or floor) of random states ...
        const CellIndex centre = random_cell(rng, map);
        for (int k = 0; k < 30; ++k) {
          const CellIndex c{centre.x + static_cast<int>(rng.below(15)) - 7,
                            centre.y + static_cast<int>(rng.below(15)) - 7};
          if (!map.contains(c)) continue;
          map.set_log_odds(c, value_in_state(rng, static_cast<int>(rng.below(3)), fc.occupied_min_log_odds));
          changed.push_back(c);
        }
        // ... scattered cells, each moved to the state next to its own (free <-> unknown <->
        // obstacle, the flips the mapper makes) ...
        for (int k = 0; k < 6; ++k) {
          const CellIndex c = random_cell(rng, map);
          const CellOdds v = map.log_odds(c);
          const int state = v < 0 ? 0 : v < fc.occupied_min_log_odds ? 1 : 2;
          const int next = state == 1 ? static_cast<int>(2 * rng.below(2)) : 1;
          map.set_log_odds(c, value_in_state(rng, next, fc.occupied_min_log_odds));
          changed.push_back(c);
        }
        // ... and what the list may hold besides: unchanged cells, repeats, cells off the map.
        changed.push_back(random_cell(rng, map));
        changed.push_back(changed.front());
        changed.push_back({-1, 3});
        changed.push_back({map.width(), map.height()});
        const LikelihoodField::Update u = incremental.update(map, changed);
        by_tiles += u == LikelihoodField::Update::kTiles;
        LikelihoodField full(options_of(fc));
        full.rebuild(map);
        expect_same_samples(
            incremental, full, map,
            std::string(fc.name) + ", seed " + std::to_string(seed) + ", round " + std::to_string(round));
        if (HasFatalFailure()) return;
      }
      EXPECT_GE(by_tiles, 20) << fc.name << ": small edits are applied by tiles, not rebuilt";
    }
  }
}

TEST(LikelihoodFieldUpdateProperty, EqualsRebuildAlongTheMappersScans) {
  // The mapper's state_flips are all update needs: random scans from random poses into a map
  // that starts unknown (first sightings, walls appearing, flicker at their faces).
  for (const FieldCase& fc : kCases) {
    Rng rng(40 + static_cast<uint64_t>(fc.occupied_min_log_odds));
    OccupancyGrid map(130, 110, kCell, {0.0, 0.0});
    OccupancyMapperOptions mo;
    mo.auto_boundary_margin = fc.kind == LikelihoodFieldKind::kObservedFaces;
    mo.obstacle_min_log_odds = fc.occupied_min_log_odds;
    OccupancyMapper mapper(mo);
    LikelihoodField incremental(options_of(fc));
    incremental.rebuild(map);
    for (int scan = 0; scan < 30; ++scan) {
      const Point2 origin{rng.uniform(1.0, 5.5), rng.uniform(1.0, 4.5)};
      std::vector<ScanRay> rays;
      for (int i = 0; i < 90; ++i) {
        const double a = 2.0 * kPi * i / 90 + rng.uniform(0.0, 0.05);
        const double r = rng.uniform(0.3, 7.0);  // some end beyond the map
        rays.push_back({origin, {origin.x + r * std::cos(a), origin.y + r * std::sin(a)}, rng.uniform01() < 0.8});
      }
      const MapUpdateStats stats = mapper.update(map, rays);
      incremental.update(map, stats.state_flips);
      LikelihoodField full(options_of(fc));
      full.rebuild(map);
      expect_same_samples(incremental, full, map, std::string(fc.name) + ", scan " + std::to_string(scan));
      if (HasFatalFailure()) return;
    }
  }
}

TEST(LikelihoodFieldUpdateProperty, ChangesOverHalfTheTilesRebuildAndStillAgree) {
  for (const FieldCase& fc : kCases) {
    Rng rng(9);
    OccupancyGrid map = random_map(rng, fc.occupied_min_log_odds);
    LikelihoodField incremental(options_of(fc));
    incremental.rebuild(map);
    std::vector<CellIndex> changed;
    for (int y = 0; y < map.height(); y += 3) {
      for (int x = 0; x < map.width(); x += 3) {
        map.set_log_odds({x, y}, map.log_odds({x, y}) >= fc.occupied_min_log_odds ? CellOdds{-9} : CellOdds{90});
        changed.push_back({x, y});
      }
    }
    EXPECT_EQ(incremental.update(map, changed), LikelihoodField::Update::kRebuilt) << fc.name;
    LikelihoodField full(options_of(fc));
    full.rebuild(map);
    expect_same_samples(incremental, full, map, fc.name);
  }
}

TEST(LikelihoodFieldUpdate, ListedCellsThatKeptTheirStateChangeNothing) {
  for (const FieldCase& fc : kCases) {
    Rng rng(5);
    OccupancyGrid map = random_map(rng, fc.occupied_min_log_odds);
    LikelihoodField field(options_of(fc));
    field.rebuild(map);
    // New values in the same state.
    const CellOdds v = map.log_odds({20, 20});
    const int state = v < 0 ? 0 : v < fc.occupied_min_log_odds ? 1 : 2;
    map.set_log_odds({20, 20}, value_in_state(rng, state, fc.occupied_min_log_odds));
    EXPECT_EQ(field.update(map, {{20, 20}, {0, 0}, {150, 96}}), LikelihoodField::Update::kUnchanged) << fc.name;
    EXPECT_EQ(field.update(map, {}), LikelihoodField::Update::kUnchanged) << fc.name;
  }
}

TEST(LikelihoodFieldUpdate, TheFacesFieldFollowsFreeCellsAndIgnoresOpenSpace) {
  // A wall cell with unknown all around has no face; seeing the cell beside it free makes one.
  SensorModelOptions o;
  o.field = LikelihoodFieldKind::kObservedFaces;
  OccupancyGrid map(90, 70, kCell, {0.0, 0.0});
  map.set_log_odds({40, 30}, 50);
  LikelihoodField field(o);
  field.rebuild(map);
  const Point2 face{41 * kCell, 30.5 * kCell};  // the wall cell's right side
  EXPECT_DOUBLE_EQ(field.interpolated_distance_m(face), o.max_distance_m);
  map.set_log_odds({41, 30}, -1);  // unknown -> free: no obstacle state changed
  EXPECT_EQ(field.update(map, {{41, 30}}), LikelihoodField::Update::kTiles);
  EXPECT_DOUBLE_EQ(field.interpolated_distance_m(face), 0.0);
  // A cell first seen free far from every obstacle touches no corner of a face.
  map.set_log_odds({10, 10}, -1);
  EXPECT_EQ(field.update(map, {{10, 10}}), LikelihoodField::Update::kUnchanged);
  LikelihoodField full(o);
  full.rebuild(map);
  expect_same_samples(field, full, map, "faces");
}

}  // namespace
}  // namespace botlab::slam
