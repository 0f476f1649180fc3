#pragma once
// Maze worlds for exploration, generated reproducibly: the project's mazes in
// data/worlds/mazes/ are made by `botlab-mazes --out-dir data/worlds/mazes` from project_mazes(),
// and a test checks that the committed files match byte for byte.
//
// Method: a perfect maze by randomized depth-first search ("recursive backtracker") over a grid
// of maze cells, then loops by removing a fraction of the remaining interior walls, chosen at
// random; so the maze has corridors, dead ends and cycles. Randomness is a SplitMix64 stream
// (S. Vigna) with rejection sampling for bounded integers: the same spec gives the same maze on
// every platform and standard library.
//
// Raster: maze cell (i, j) is a corridor_m x corridor_m square of free space; walls between
// and around the cells are wall_m thick; everything inside the outer wall's outline is free
// (log-odds -127) or wall (+127), the margin outside it unknown (0), as in BotLab's maps.
// The start pose is the centre of maze cell `start`, placed at the world origin, heading 0.
#include <cstdint>
#include <string>
#include <vector>

#include "botlab/common/occupancy_grid.hpp"
#include "botlab/common/pose2.hpp"

namespace botlab::explore {

struct MazeSpec {
  std::string name;  // file stem
  std::string description;
  int columns = 4;              // maze cells along x
  int rows = 4;                 // maze cells along y
  double corridor_m = 0.5;      // free width of a corridor
  double wall_m = 0.1;          // wall thickness
  double loop_fraction = 0.15;  // fraction of the perfect maze's interior walls removed, [0, 1]
  int start_column = 0;         // maze cell at the world origin
  int start_row = 0;
  uint64_t seed = 1;
  double margin_m = 0.5;  // unknown border around the outer wall
  double meters_per_cell = 0.05;

  // Throws std::invalid_argument naming the bad field. Lengths must be whole numbers of cells.
  void check() const;
};

struct Maze {
  MazeSpec spec;
  OccupancyGrid grid;
  Pose2 start;        // (0, 0, 0): the centre of the start cell
  int dead_ends = 0;  // maze cells with one open side
  int loops = 0;      // walls removed after the perfect maze
};

Maze generate_maze(const MazeSpec& spec);

// The project's maze worlds (data/worlds/mazes/<name>.map).
std::vector<MazeSpec> project_mazes();

}  // namespace botlab::explore
