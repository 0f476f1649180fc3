// botlab-map: inspect and render BotLab .map files, and write their obstacle distance grids.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/evaluation/map_agreement.hpp"
#include "botlab/planning/distance_grid.hpp"

namespace {

namespace planning = botlab::planning;

// `value` [m] to `digits` significant digits ("inf" for a cell with no obstacle anywhere).
std::string metres_text(double value, int digits) {
  if (std::isinf(value)) return "inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

// The grid as CSV, one row per cell, row y = 0 first (the .map's order): cell indices, the cell
// centre in the map frame [m] to 9 significant digits (-2.575, not -2.5749999999999997), the
// map's log-odds and the distance [m] from the cell centre to the nearest obstacle cell's centre
// to 6 significant digits (micrometres below 1 m; 0 on obstacles, inf when the map has none).
void write_distance_csv(const botlab::OccupancyGrid& map, const planning::DistanceGrid& grid, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "cell_x,cell_y,x_m,y_m,log_odds,distance_m\n";
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const botlab::CellIndex c{x, y};
      const botlab::Point2 centre = grid.cell_center(c);
      out << x << ',' << y << ',' << metres_text(centre.x, 9) << ',' << metres_text(centre.y, 9) << ','
          << static_cast<int>(map.cells()[grid.index(c)]) << ',' << metres_text(grid.distance_m(c), 6) << '\n';
    }
  }
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
}

// Largest finite distance [m] of the grid; 0 when there is none.
float max_finite_distance_m(const planning::DistanceGrid& grid) {
  float max_m = 0.0f;
  for (float d : grid.distances_m()) {
    if (std::isfinite(d)) max_m = std::max(max_m, d);
  }
  return max_m;
}

// The distances as a picture: viridis from 0 m (dark blue) to the largest distance (yellow),
// obstacle cells black, +y up as in render_grid; a colour bar on the right labelled in metres.
cv::Mat render_distances(const planning::DistanceGrid& grid, int pixels_per_cell) {
  const float max_m = max_finite_distance_m(grid);
  cv::Mat level(grid.height(), grid.width(), CV_8UC1);
  cv::Mat obstacle(grid.height(), grid.width(), CV_8UC1);
  for (int y = 0; y < grid.height(); ++y) {
    const int row = grid.height() - 1 - y;
    for (int x = 0; x < grid.width(); ++x) {
      const float d = grid.distance_m({x, y});
      const float fraction = max_m > 0 && std::isfinite(d) ? d / max_m : 1.0f;
      level.at<uint8_t>(row, x) = static_cast<uint8_t>(std::lround(255.0f * fraction));
      obstacle.at<uint8_t>(row, x) = grid.is_obstacle({x, y}) ? 255 : 0;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(level, colour, cv::COLORMAP_VIRIDIS);
  colour.setTo(cv::Scalar(0, 0, 0), obstacle);
  cv::Mat map_image;
  cv::resize(colour, map_image, cv::Size(), pixels_per_cell, pixels_per_cell, cv::INTER_NEAREST);

  // Colour bar: 16 px wide, full height, with the two end values and the middle one.
  const int bar_width = 16, label_width = 70, margin = 8;
  const int height = std::max(map_image.rows, 120);
  cv::Mat image(height, map_image.cols + margin + bar_width + label_width, CV_8UC3, cv::Scalar(255, 255, 255));
  map_image.copyTo(image(cv::Rect(0, 0, map_image.cols, map_image.rows)));
  const int bar_x = map_image.cols + margin, bar_top = 6, bar_bottom = height - 6;
  cv::Mat bar_level(bar_bottom - bar_top, 1, CV_8UC1);
  for (int r = 0; r < bar_level.rows; ++r) {
    bar_level.at<uint8_t>(r, 0) =
        static_cast<uint8_t>(std::lround(255.0 * (bar_level.rows - 1 - r) / std::max(1, bar_level.rows - 1)));
  }
  cv::Mat bar, wide_bar;
  cv::applyColorMap(bar_level, bar, cv::COLORMAP_VIRIDIS);
  cv::resize(bar, wide_bar, cv::Size(bar_width, bar.rows), 0, 0, cv::INTER_NEAREST);
  wide_bar.copyTo(image(cv::Rect(bar_x, bar_top, bar_width, wide_bar.rows)));
  const auto label = [&](double value_m, int y) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f m", value_m);
    cv::putText(image, text, {bar_x + bar_width + 4, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  };
  label(max_m, bar_top + 10);
  label(max_m / 2.0, (bar_top + bar_bottom) / 2 + 4);
  label(0.0, bar_bottom);
  return image;
}

// The command line: one subcommand, its options filled in.
struct MapCommand {
  std::string map_path;
  bool as_json = false;
  std::string png_path;
  int pixels_per_cell = 2;
  std::string other_path;
  std::string csv_path, distance_png;
  planning::DistanceGridOptions distance_options;
  CLI::App* info = nullptr;
  CLI::App* render = nullptr;
  CLI::App* compare = nullptr;
  CLI::App* distances = nullptr;
};

void add_subcommands(CLI::App& app, MapCommand& c) {
  app.require_subcommand(1);
  c.info = app.add_subcommand("info", "Size, origin, resolution and cell counts");
  c.info->add_option("map", c.map_path, ".map file")->required();
  c.info->add_flag("--json", c.as_json, "Print JSON");

  c.render = app.add_subcommand("render", "Write the map as a PNG (occupied dark, free light, unknown gray)");
  c.render->add_option("map", c.map_path, ".map file")->required();
  c.render->add_option("--png", c.png_path, "Output PNG file")->required();
  c.render->add_option("--pixels-per-cell", c.pixels_per_cell, "Scale")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));

  c.compare = app.add_subcommand("compare", "Agreement of two maps: same sign on the cells known in both");
  c.compare->add_option("map", c.map_path, "First .map file")->required();
  c.compare->add_option("other", c.other_path, "Second .map file")->required();

  c.distances = app.add_subcommand(
      "distances", "Write the planner's obstacle distance grid: metres from each cell to the nearest obstacle");
  c.distances->add_option("map", c.map_path, ".map file")->required();
  c.distances
      ->add_option("--csv", c.csv_path,
                   "Output CSV: cell_x,cell_y,x_m,y_m,log_odds,distance_m per cell, row y = 0 first")
      ->required();
  c.distances->add_option("--png", c.distance_png, "Also write the distances as a colour image with a colour bar");
  c.distances
      ->add_option("--obstacle-min-log-odds", c.distance_options.obstacle_min_log_odds,
                   "Cells with log-odds >= this are obstacles (0: occupied and unknown, BotLab's rule; "
                   "1: unknown is free)")
      ->check(CLI::Range(-127, 128))
      ->capture_default_str();
  c.distances->add_option("--pixels-per-cell", c.pixels_per_cell, "PNG scale")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
}

void run_distances(const MapCommand& c, const botlab::OccupancyGrid& grid) {
  const planning::DistanceGrid distance_grid(grid, c.distance_options);
  write_distance_csv(grid, distance_grid, c.csv_path);
  std::size_t obstacles = 0;
  for (int64_t k : distance_grid.all_squared_cells()) obstacles += k == 0;
  std::printf("%s: %d x %d cells, %zu obstacles (log-odds >= %d), largest distance %.3f m -> %s\n", c.map_path.c_str(),
              grid.width(), grid.height(), obstacles, c.distance_options.obstacle_min_log_odds,
              max_finite_distance_m(distance_grid), c.csv_path.c_str());
  if (!c.distance_png.empty()) {
    botlab::write_png(render_distances(distance_grid, c.pixels_per_cell), c.distance_png);
    std::printf("  -> %s\n", c.distance_png.c_str());
  }
}

// What `info` reports of a map.
struct MapInfo {
  std::string path;
  int width = 0, height = 0;
  double meters_per_cell = 0.0;
  botlab::Point2 origin;
  std::size_t occupied_cells = 0, free_cells = 0, unknown_cells = 0;
};

MapInfo map_info(const std::string& path, const botlab::OccupancyGrid& grid) {
  MapInfo info{path, grid.width(), grid.height(), grid.meters_per_cell(), grid.origin()};
  for (auto c : grid.cells()) {
    info.occupied_cells += c > 0;
    info.free_cells += c < 0;
  }
  info.unknown_cells = grid.num_cells() - info.occupied_cells - info.free_cells;
  return info;
}

nlohmann::json to_json(const MapInfo& i) {
  return {{"path", i.path},
          {"width", i.width},
          {"height", i.height},
          {"meters_per_cell", i.meters_per_cell},
          {"origin", {i.origin.x, i.origin.y}},
          {"occupied_cells", i.occupied_cells},
          {"free_cells", i.free_cells},
          {"unknown_cells", i.unknown_cells}};
}

void print_info(const MapInfo& i) {
  std::printf(
      "%s: %d x %d cells of %.3f m (%.2f m x %.2f m), origin (%.3f, %.3f)\n"
      "  occupied %zu, free %zu, unknown %zu\n",
      i.path.c_str(), i.width, i.height, i.meters_per_cell, i.width * i.meters_per_cell, i.height * i.meters_per_cell,
      i.origin.x, i.origin.y, i.occupied_cells, i.free_cells, i.unknown_cells);
}

void run_command(const MapCommand& c) {
  const botlab::OccupancyGrid grid = botlab::read_map_file(c.map_path);
  if (*c.distances) {
    run_distances(c, grid);
  } else if (*c.compare) {
    std::cout << botlab::evaluation::describe(
        botlab::evaluation::compare_maps(grid, botlab::read_map_file(c.other_path)));
  } else if (*c.info) {
    const MapInfo info = map_info(c.map_path, grid);
    if (c.as_json) {
      std::cout << to_json(info).dump(2) << "\n";
    } else {
      print_info(info);
    }
  } else if (*c.render) {
    botlab::write_png(botlab::render_grid(grid, {c.pixels_per_cell}), c.png_path);
    std::printf("%s -> %s\n", c.map_path.c_str(), c.png_path.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"botlab-map: inspect and render BotLab .map occupancy grids"};
  MapCommand command;
  add_subcommands(app, command);
  CLI11_PARSE(app, argc, argv);
  try {
    run_command(command);
  } catch (const std::exception& e) {
    std::cerr << "botlab-map: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
