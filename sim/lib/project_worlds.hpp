#pragma once
// The project's own simulator worlds, committed as data/worlds/<name>.map. These definitions are
// the source: `botlab-sim-worlds --out-dir data/worlds` regenerates the files byte for byte, and
// a unit test checks that the committed files match.
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::sim {

struct ProjectWorld {
  std::string name;  // file stem
  std::string description;
  Pose2 start;  // a free start pose
  OccupancyGrid grid;
};

std::vector<ProjectWorld> project_worlds();

}  // namespace botlab::sim
