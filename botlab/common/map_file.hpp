#pragma once
// The BotLab `.map` text format:
//   line 1: origin_x origin_y width height meters_per_cell
//   then `height` lines of `width` integers in [-128, 127] (int8 log-odds), row y = 0 first.
// Reading is strict: anything else is an InputError naming the file and line.
#include <cstddef>
#include <string>

#include "botlab/common/occupancy_grid.hpp"

namespace botlab {

struct MapReadOptions {
  // Grids with more cells are refused from the header, before anything is allocated.
  // Default 64 Mi cells (64 MiB): a 400 m x 400 m world at 5 cm.
  std::size_t max_cells = std::size_t{1} << 26;
};

OccupancyGrid read_map_file(const std::string& path, const MapReadOptions& options = {});
// Parses map text; `source_name` names it in errors.
OccupancyGrid parse_map_text(std::string text, const std::string& source_name, const MapReadOptions& options = {});

// Writes the grid in the same format, byte for byte as BotLab writes it (each value followed by
// a space, one row per line). Throws std::runtime_error when the file cannot be written.
void write_map_file(const OccupancyGrid& grid, const std::string& path);
std::string format_map_text(const OccupancyGrid& grid);

}  // namespace botlab
