#include "sim/tools/log_world.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/lib/grid_ray.hpp"
#include "sim/lib/world.hpp"
#include "sim/lib/world_builder.hpp"

namespace botlab::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 4 m x 3 m room (0.1 m walls) with a box, inside a larger grid of free space: the lidar
// inside the room cannot see out, so everything outside the room must come out closed.
OccupancyGrid room_in_open_space() {
  GridBuilder b(8.0, 7.0, 0.05, {-4.0, -3.5}, kFreeOdds);
  b.room({-2.0, -1.5}, {2.0, 1.5}, 0.1);
  b.fill_rect({0.5, 0.3}, {1.0, 0.8}, kWallOdds);
  return b.grid();
}

// An exact 360-ray clockwise scan (BotLab's convention) from `pose`, stamped `utime`.
slam::LidarScan scan_from(const World& world, const Pose2& pose, TimestampUs utime) {
  slam::LidarScan s;
  s.utime = utime;
  for (int i = 0; i < 360; ++i) {
    const double sensor_angle = 2 * kPi * (1.0 - (i + 0.5) / 360.0);
    const RayHit h = cast_ray(world, {pose.x, pose.y}, pose.theta - sensor_angle, 12.0);
    s.ranges_m.push_back(h.hit ? static_cast<float>(h.range_m) : 0.0f);
    s.angles_rad.push_back(static_cast<float>(sensor_angle));
    s.ray_times_us.push_back(utime);
  }
  return s;
}

struct Recording {
  std::vector<slam::LidarScan> scans;
  std::map<TimestampUs, Pose2> truth;
  TruthAt truth_at() const {
    return [this](TimestampUs t) -> std::optional<Pose2> {
      const auto it = truth.find(t);
      if (it == truth.end()) return std::nullopt;
      return it->second;
    };
  }
};

Recording record(const World& world) {
  Recording r;
  const Pose2 poses[] = {{-1.5, -1.0, 0.0}, {-1.0, 1.0, 1.0}, {1.5, -1.0, 2.0}, {0.0, 0.0, -0.5}, {1.6, 1.2, 3.0}};
  TimestampUs t = 1'000'000;
  for (const Pose2& p : poses) {
    r.scans.push_back(scan_from(world, p, t));
    r.truth[t] = p;
    t += 100'000;
  }
  return r;
}

TEST(LogWorld, OnlyWhatTheLidarSawIsFreeAndTheWorldIsClosed) {
  const OccupancyGrid truth = room_in_open_space();
  const World true_world(truth);
  const Recording rec = record(true_world);
  const LogWorld w = world_from_scans(rec.scans, rec.truth_at());
  EXPECT_EQ(w.stats.scans_drawn, 5u);
  EXPECT_EQ(w.stats.scans_without_truth, 0u);
  const OccupancyGrid& g = w.world;
  ASSERT_GT(g.width(), 0);
  EXPECT_EQ(w.stats.free_cells + w.stats.wall_cells + w.stats.closed_cells, g.num_cells());
  std::size_t free_cells = 0;
  std::size_t free_in_true_wall = 0;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const CellOdds v = g.log_odds({x, y});
      ASSERT_TRUE(v == 127 || v == -127) << x << "," << y;
      const bool edge = x == 0 || y == 0 || x == g.width() - 1 || y == g.height() - 1;
      if (edge) {
        EXPECT_EQ(v, 127) << "free cell on the edge " << x << "," << y;
      }
      if (v != -127) continue;
      ++free_cells;
      const Point2 c = g.cell_center({x, y});
      // Nothing outside the room was seen: it is all closed.
      EXPECT_TRUE(std::abs(c.x) < 2.0 && std::abs(c.y) < 1.5) << "free outside the room at " << c.x << "," << c.y;
      free_in_true_wall += true_world.is_wall(true_world.cell_at(c).x, true_world.cell_at(c).y);
      // The drawn map says free here too (the closing never frees a cell).
      EXPECT_LT(w.drawn.log_odds({x, y}), 0);
    }
  }
  EXPECT_EQ(free_in_true_wall, 0u);
  // The room's floor (4 m x 3 m less the box) is nearly all seen from five poses (a hit on a
  // face at a cell boundary may mark the free cell in front: the mapper's endpoint rule).
  const double free_area = static_cast<double>(free_cells) * 0.05 * 0.05;
  EXPECT_GT(free_area, 0.9 * (12.0 - 0.25)) << free_area;
  EXPECT_LE(free_area, 12.0 - 0.25 + 1e-9);
  // The grid is the observed box (the floor and the walls' hit faces) plus the margin of two
  // closed cells on each side.
  EXPECT_GE(g.width() * 0.05, 4.0 + 4 * 0.05 - 1e-9);
  EXPECT_LE(g.width() * 0.05, 4.2 + 4 * 0.05 + 1e-9);
  EXPECT_GE(g.height() * 0.05, 3.0 + 4 * 0.05 - 1e-9);
  EXPECT_LE(g.height() * 0.05, 3.2 + 4 * 0.05 + 1e-9);
}

TEST(LogWorld, ScansWithoutTruthAreCountedNotDrawn) {
  const World true_world(room_in_open_space());
  Recording rec = record(true_world);
  rec.truth.erase(rec.truth.begin());
  const LogWorld w = world_from_scans(rec.scans, rec.truth_at());
  EXPECT_EQ(w.stats.scans_drawn, 4u);
  EXPECT_EQ(w.stats.scans_without_truth, 1u);
}

TEST(LogWorld, NothingObservedOrTooLargeIsAClearError) {
  const World true_world(room_in_open_space());
  const Recording rec = record(true_world);
  const TruthAt none = [](TimestampUs) { return std::optional<Pose2>(); };
  try {
    world_from_scans(rec.scans, none);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing was observed"), std::string::npos) << e.what();
  }
  LogWorldOptions small;
  small.max_cells = 1000;
  try {
    world_from_scans(rec.scans, rec.truth_at(), small);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 1000 cells"), std::string::npos) << e.what();
  }
  LogWorldOptions bad;
  bad.wall_margin_cells = 0;
  EXPECT_THROW(world_from_scans(rec.scans, rec.truth_at(), bad), std::invalid_argument);
  bad = {};
  bad.meters_per_cell = 0.0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

TEST(LogWorld, ClosingMakesUnknownAndOccupiedWalls) {
  OccupancyGrid g(3, 1, 0.05);
  g.set_log_odds({0, 0}, -3);
  g.set_log_odds({2, 0}, 5);
  const OccupancyGrid c = close_unobserved(g);
  EXPECT_EQ(c.log_odds({0, 0}), -127);
  EXPECT_EQ(c.log_odds({1, 0}), 127);
  EXPECT_EQ(c.log_odds({2, 0}), 127);
}

}  // namespace
}  // namespace botlab::sim
