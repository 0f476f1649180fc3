#include "sim/lib/project_worlds.hpp"

#include "sim/lib/world_builder.hpp"

namespace botlab::sim {
namespace {

constexpr double kCellM = 0.05;
constexpr double kWallM = 0.10;  // two cells

// A 5 m x 4 m room centred on the origin with three boxes, clear of the 1 m square that
// `--script square` drives from the origin.
ProjectWorld room_boxes() {
  GridBuilder b(5.4, 4.4, kCellM, {-2.7, -2.2}, 0);
  b.room({-2.5, -2.0}, {2.5, 2.0}, kWallM)
      .fill_rect({1.5, 0.5}, {2.0, 1.0}, kWallOdds)
      .fill_rect({-1.6, -1.4}, {-1.2, -0.6}, kWallOdds)
      .fill_rect({0.5, -1.3}, {0.8, -1.0}, kWallOdds);
  return {"room_boxes_5mx4m_5cm",
          "5 m x 4 m room, 0.1 m walls, boxes 0.5 x 0.5 m at (1.75, 0.75), 0.4 x 0.8 m at "
          "(-1.4, -1.0) and 0.3 x 0.3 m at (0.65, -1.15)",
          {0.0, 0.0, 0.0},
          b.grid()};
}

// A 1 m wide corridor looping around an 6 m x 4 m block (its inside unknown, as a mapping robot
// would leave it), with one pillar in the west corridor: a loop for SLAM loop closure.
ProjectWorld corridor_loop() {
  GridBuilder b(8.4, 6.4, kCellM, {-4.2, -3.2}, 0);
  b.room({-4.0, -3.0}, {4.0, 3.0}, kWallM)
      .fill_rect({-3.0, -2.0}, {3.0, 2.0}, kWallOdds)
      .fill_rect({-3.0 + kWallM, -2.0 + kWallM}, {3.0 - kWallM, 2.0 - kWallM}, 0)
      .fill_rect({-3.7, -0.1}, {-3.5, 0.1}, kWallOdds);
  return {"corridor_loop_8mx6m_5cm",
          "1 m wide corridor loop inside an 8 m x 6 m outline around a 6 m x 4 m block, pillar "
          "0.2 x 0.2 m at (-3.6, 0)",
          {0.0, -2.5, 0.0},
          b.grid()};
}

// A 12 m x 12 m walled arena with nothing in it, centred on the origin: room for the
// experiments (scripts/experiments) that drive metres in one direction (speed steps, a
// calibration sweep rocking back and forth, long straight drives).
ProjectWorld open_arena() {
  GridBuilder b(12.4, 12.4, kCellM, {-6.2, -6.2}, 0);
  b.room({-6.0, -6.0}, {6.0, 6.0}, kWallM);
  return {"open_arena_12mx12m_5cm",
          "12 m x 12 m empty arena centred on the origin, 0.1 m walls",
          {0.0, 0.0, 0.0},
          b.grid()};
}

}  // namespace

std::vector<ProjectWorld> project_worlds() { return {room_boxes(), corridor_loop(), open_arena()}; }

}  // namespace botlab::sim
