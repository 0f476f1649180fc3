#pragma once
// Fresh worlds for the global-localization experiment, so that its numbers do not come from the
// few worlds it was tuned on (issue 17):
//  - generated mazes (botlab::explore::generate_maze) from a short spec, new seeds on demand.
//    A maze of equal corridors and equal walls is full of look-alike places (every straight
//    stretch, corner and T-junction repeats), the hard case for global localization;
//  - a room mirror-symmetric about both axes (so also symmetric under a half turn about its
//    centre): every pose has a twin that sees exactly the same scans, and no filter can tell
//    them apart; the right answer there is "ambiguous", never "confident".
#include <string>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/explore/maze.hpp"

namespace botlab::sim::experiments {

struct LocalizationWorld {
  std::string name;  // file stem
  std::string description;
  OccupancyGrid grid;
};

// "COLUMNSxROWS:CORRIDOR_M:SEED[:LOOP_FRACTION]", e.g. "7x7:0.5:101" or "6x6:0.45:7:0.4"
// (loop fraction default 0.15; walls 0.1 m, 5 cm cells, start cell (0, 0)); the name is
// maze_<C>x<R>_<corridor>m_s<SEED>[_l<loop>]. Throws std::invalid_argument naming the spec and
// the part that is wrong (and MazeSpec::check's reasons).
explore::MazeSpec parse_maze_spec(const std::string& spec);
LocalizationWorld generated_maze(const std::string& spec);

// A 4 m x 3 m room (0.1 m walls) with four 0.4 m x 0.4 m boxes centred at (+-1.0, +-0.7) and
// two 0.2 m x 0.6 m bars at (+-0.5, 0), mirror-symmetric about x = 0 and y = 0 cell for cell,
// so the map turned by pi about the origin is the map itself.
LocalizationWorld symmetric_room();

}  // namespace botlab::sim::experiments
