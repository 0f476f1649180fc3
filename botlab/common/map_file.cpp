#include "botlab/common/map_file.hpp"

#include <fstream>
#include <stdexcept>

#include "botlab/common/input_error.hpp"
#include "botlab/common/text_scan.hpp"

namespace botlab {

OccupancyGrid parse_map_text(std::string text, const std::string& source_name, const MapReadOptions& options) {
  const TextLines lines(std::move(text));
  if (lines.size() == 0) {
    throw InputError(source_name, 1, "empty file; expected header 'origin_x origin_y width height meters_per_cell'");
  }
  const auto header = split_tokens(lines.line(0));
  if (header.size() != 5) {
    throw InputError(source_name, 1,
                     "header has " + std::to_string(header.size()) +
                         " values; expected 5: origin_x origin_y width height meters_per_cell");
  }
  double origin_x = 0, origin_y = 0, meters_per_cell = 0;
  int64_t width = 0, height = 0;
  if (!parse_double(header[0], origin_x)) {
    throw InputError(source_name, 1, "origin_x " + quoted(header[0]) + " is not a finite number");
  }
  if (!parse_double(header[1], origin_y)) {
    throw InputError(source_name, 1, "origin_y " + quoted(header[1]) + " is not a finite number");
  }
  if (!parse_int64(header[2], width) || width <= 0) {
    throw InputError(source_name, 1, "width " + quoted(header[2]) + " is not a positive integer");
  }
  if (!parse_int64(header[3], height) || height <= 0) {
    throw InputError(source_name, 1, "height " + quoted(header[3]) + " is not a positive integer");
  }
  if (!parse_double(header[4], meters_per_cell) || meters_per_cell <= 0) {
    throw InputError(source_name, 1, "meters_per_cell " + quoted(header[4]) + " is not a positive number");
  }
  // Checked without overflow: width and height are each at most max_cells here.
  const auto max_cells = static_cast<int64_t>(options.max_cells);
  if (width > max_cells || height > max_cells || width * height > max_cells) {
    throw InputError(source_name, 1,
                     "grid of " + std::to_string(width) + " x " + std::to_string(height) +
                         " cells exceeds the limit of " + std::to_string(options.max_cells) + " cells");
  }

  OccupancyGrid grid(static_cast<int>(width), static_cast<int>(height), meters_per_cell, {origin_x, origin_y});
  auto& cells = grid.mutable_cells();
  std::size_t next_cell = 0;
  for (int64_t row = 0; row < height; ++row) {
    const std::size_t line_index = static_cast<std::size_t>(row) + 1;
    const int line_number = static_cast<int>(line_index) + 1;
    if (line_index >= lines.size()) {
      throw InputError(source_name, line_number,
                       "file ends after " + std::to_string(row) + " of " + std::to_string(height) +
                           " rows; expected a row of " + std::to_string(width) + " values");
    }
    const auto tokens = split_tokens(lines.line(line_index));
    if (static_cast<int64_t>(tokens.size()) != width) {
      throw InputError(source_name, line_number,
                       "row " + std::to_string(row) + " has " + std::to_string(tokens.size()) + " values; expected " +
                           std::to_string(width));
    }
    for (std::size_t col = 0; col < tokens.size(); ++col) {
      int64_t value = 0;
      if (!parse_int64(tokens[col], value)) {
        throw InputError(source_name, line_number,
                         "value " + std::to_string(col + 1) + " " + quoted(tokens[col]) + " is not an integer");
      }
      if (value < -128 || value > 127) {
        throw InputError(source_name, line_number,
                         "value " + std::to_string(col + 1) + " (" + std::to_string(value) +
                             ") is outside the int8 log-odds range [-128, 127]");
      }
      cells[next_cell++] = static_cast<CellOdds>(value);
    }
  }
  for (std::size_t i = static_cast<std::size_t>(height) + 1; i < lines.size(); ++i) {
    if (!is_blank(lines.line(i))) {
      throw InputError(source_name, static_cast<int>(i) + 1,
                       "unexpected content after the " + std::to_string(height) + " rows the header declares");
    }
  }
  return grid;
}

OccupancyGrid read_map_file(const std::string& path, const MapReadOptions& options) {
  // Longest value "-128 " is 5 bytes; allow generous whitespace and a header.
  const std::size_t max_bytes = options.max_cells * 8 + 4096;
  return parse_map_text(read_text_file(path, max_bytes), path, options);
}

std::string format_map_text(const OccupancyGrid& grid) {
  std::string out;
  out.reserve(grid.num_cells() * 3 + 64);
  out += format_shortest(grid.origin().x) + ' ' + format_shortest(grid.origin().y) + ' ' +
         std::to_string(grid.width()) + ' ' + std::to_string(grid.height()) + ' ' +
         format_shortest(grid.meters_per_cell()) + '\n';
  const auto& cells = grid.cells();
  std::size_t i = 0;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      out += std::to_string(static_cast<int>(cells[i++]));
      out += ' ';
    }
    out += '\n';
  }
  return out;
}

void write_map_file(const OccupancyGrid& grid, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const std::string text = format_map_text(grid);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace botlab
