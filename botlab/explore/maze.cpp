#include "botlab/explore/maze.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace botlab::explore {
namespace {

// SplitMix64 (S. Vigna, public domain): a 64-bit stream, identical everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n), n > 0, by rejection (no modulo bias).
  uint64_t below(uint64_t n) {
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t v = next();
    while (v >= limit) v = next();
    return v % n;
  }

 private:
  uint64_t state_;
};

// Whole cells in a length, or -1 when it is not a whole number of cells.
int whole_cells(double length_m, double meters_per_cell) {
  const double n = length_m / meters_per_cell;
  const double r = std::round(n);
  return std::fabs(n - r) < 1e-6 && r >= 0 ? static_cast<int>(r) : -1;
}

}  // namespace

void MazeSpec::check() const {
  auto require = [this](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument("MazeSpec " + name + ": " + what);
  };
  require(columns >= 1 && rows >= 1 && columns <= 1000 && rows <= 1000, "columns and rows must be in [1, 1000]");
  require(std::isfinite(meters_per_cell) && meters_per_cell > 0.0, "meters_per_cell must be > 0");
  require(whole_cells(corridor_m, meters_per_cell) >= 1, "corridor_m must be a positive whole number of cells");
  require(whole_cells(wall_m, meters_per_cell) >= 1, "wall_m must be a positive whole number of cells");
  require(whole_cells(margin_m, meters_per_cell) >= 0, "margin_m must be a whole number of cells");
  require(loop_fraction >= 0.0 && loop_fraction <= 1.0, "loop_fraction must be in [0, 1]");
  require(start_column >= 0 && start_column < columns && start_row >= 0 && start_row < rows,
          "the start cell must be in the maze");
}

namespace {

// The walls between maze cells: east[at(i, j)] between (i, j) and (i + 1, j); north[at(i, j)]
// between (i, j) and (i, j + 1). 1: a wall.
struct MazeWalls {
  int nc = 0;
  int nr = 0;
  std::vector<uint8_t> east;
  std::vector<uint8_t> north;

  MazeWalls(int columns, int rows)
      : nc(columns),
        nr(rows),
        east(static_cast<std::size_t>(columns * rows), 1),
        north(static_cast<std::size_t>(columns * rows), 1) {}
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(j * nc + i); }
  // Open sides of cell (i, j) inside the maze.
  int open_sides(int i, int j) const {
    int s = 0;
    if (i + 1 < nc && !east[at(i, j)]) ++s;
    if (i > 0 && !east[at(i - 1, j)]) ++s;
    if (j + 1 < nr && !north[at(i, j)]) ++s;
    if (j > 0 && !north[at(i, j - 1)]) ++s;
    return s;
  }
};

// A perfect maze: randomized depth-first search from the start cell.
void carve_perfect_maze(const MazeSpec& spec, SplitMix64& rng, MazeWalls& walls) {
  const int nc = walls.nc;
  const int nr = walls.nr;
  std::vector<uint8_t> visited(static_cast<std::size_t>(nc * nr), 0);
  std::vector<std::pair<int, int>> stack{{spec.start_column, spec.start_row}};
  visited[walls.at(spec.start_column, spec.start_row)] = 1;
  constexpr int kDi[4] = {1, -1, 0, 0};
  constexpr int kDj[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    int options[4];
    int n = 0;
    for (int k = 0; k < 4; ++k) {
      const int ni = i + kDi[k];
      const int nj = j + kDj[k];
      if (ni >= 0 && nj >= 0 && ni < nc && nj < nr && !visited[walls.at(ni, nj)]) options[n++] = k;
    }
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int k = options[rng.below(static_cast<uint64_t>(n))];
    const int ni = i + kDi[k];
    const int nj = j + kDj[k];
    if (k == 0) walls.east[walls.at(i, j)] = 0;
    if (k == 1) walls.east[walls.at(ni, nj)] = 0;
    if (k == 2) walls.north[walls.at(i, j)] = 0;
    if (k == 3) walls.north[walls.at(ni, nj)] = 0;
    visited[walls.at(ni, nj)] = 1;
    stack.push_back({ni, nj});
  }
}

// Loops: removes a fraction of the remaining interior walls (a random subset, Fisher-Yates);
// returns how many.
int add_loops(const MazeSpec& spec, SplitMix64& rng, MazeWalls& walls) {
  std::vector<std::pair<int, std::size_t>> interior;  // (0 east / 1 north, index)
  for (int j = 0; j < walls.nr; ++j) {
    for (int i = 0; i < walls.nc; ++i) {
      if (i + 1 < walls.nc && walls.east[walls.at(i, j)]) interior.push_back({0, walls.at(i, j)});
      if (j + 1 < walls.nr && walls.north[walls.at(i, j)]) interior.push_back({1, walls.at(i, j)});
    }
  }
  for (std::size_t k = interior.size(); k > 1; --k) {
    std::swap(interior[k - 1], interior[rng.below(k)]);
  }
  const auto removed =
      static_cast<std::size_t>(std::floor(spec.loop_fraction * static_cast<double>(interior.size()) + 1e-9));
  for (std::size_t k = 0; k < removed; ++k) {
    (interior[k].first == 0 ? walls.east : walls.north)[interior[k].second] = 0;
  }
  return static_cast<int>(removed);
}

// The maze as a grid, in cells: corridor c, wall w, pitch p = c + w, margin g; the start cell's
// centre at the world origin.
OccupancyGrid raster(const MazeSpec& spec, const MazeWalls& walls) {
  const double m = spec.meters_per_cell;
  const int c = whole_cells(spec.corridor_m, m);
  const int w = whole_cells(spec.wall_m, m);
  const int g = whole_cells(spec.margin_m, m);
  const int p = c + w;
  const int width = g + w + walls.nc * p + g;
  const int height = g + w + walls.nr * p + g;
  // Corridor widths of an odd number of cells put the start on a cell centre, even ones on a
  // cell corner.
  const double start_x = (g + w + spec.start_column * p) * m + spec.corridor_m / 2.0;
  const double start_y = (g + w + spec.start_row * p) * m + spec.corridor_m / 2.0;
  // Rounded to 1e-9 m so the origin prints as the decimal it is (e.g. -2.65, not -2.6500000000000004).
  auto tidy = [](double v) { return std::round(v * 1e9) / 1e9; };
  OccupancyGrid grid(width, height, m, {tidy(-start_x), tidy(-start_y)});
  auto fill = [&](int x0, int y0, int x1, int y1, CellOdds v) {  // [x0, x1) x [y0, y1)
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) grid.set_log_odds({x, y}, v);
    }
  };
  constexpr CellOdds kWall = 127;
  constexpr CellOdds kFree = -127;
  fill(g, g, width - g, height - g, kWall);
  for (int j = 0; j < walls.nr; ++j) {
    for (int i = 0; i < walls.nc; ++i) {
      const int x0 = g + w + i * p;
      const int y0 = g + w + j * p;
      fill(x0, y0, x0 + c, y0 + c, kFree);
      if (i + 1 < walls.nc && !walls.east[walls.at(i, j)]) fill(x0 + c, y0, x0 + p, y0 + c, kFree);
      if (j + 1 < walls.nr && !walls.north[walls.at(i, j)]) fill(x0, y0 + c, x0 + c, y0 + p, kFree);
    }
  }
  return grid;
}

}  // namespace

Maze generate_maze(const MazeSpec& spec) {
  spec.check();
  MazeWalls walls(spec.columns, spec.rows);
  SplitMix64 rng(spec.seed);
  carve_perfect_maze(spec, rng, walls);
  Maze maze;
  maze.spec = spec;
  maze.loops = add_loops(spec, rng, walls);
  for (int j = 0; j < walls.nr; ++j) {
    for (int i = 0; i < walls.nc; ++i) maze.dead_ends += walls.open_sides(i, j) == 1 ? 1 : 0;
  }
  maze.grid = raster(spec, walls);
  maze.start = {0.0, 0.0, 0.0};
  return maze;
}

std::vector<MazeSpec> project_mazes() {
  std::vector<MazeSpec> mazes;
  {
    MazeSpec s;
    s.name = "maze_small_3x3_0p5m";
    s.description = "3 x 3 maze cells, 0.5 m corridors, 0.1 m walls, one loop; for the integration tests";
    s.columns = 3;
    s.rows = 3;
    s.corridor_m = 0.5;
    s.loop_fraction = 0.25;
    s.start_column = 1;
    s.start_row = 1;
    s.seed = 11;
    mazes.push_back(s);
  }
  {
    MazeSpec s;
    s.name = "maze_7x7_0p5m";
    s.description = "7 x 7 maze cells (4.3 m square), 0.5 m corridors, 0.1 m walls, dead ends and loops";
    s.columns = 7;
    s.rows = 7;
    s.corridor_m = 0.5;
    s.loop_fraction = 0.15;
    s.start_column = 3;
    s.start_row = 3;
    s.seed = 7;
    mazes.push_back(s);
  }
  {
    MazeSpec s;
    s.name = "maze_8x6_0p45m";
    s.description = "8 x 6 maze cells (4.5 m x 3.4 m), 0.45 m corridors, 0.1 m walls, dead ends and loops";
    s.columns = 8;
    s.rows = 6;
    s.corridor_m = 0.45;
    s.loop_fraction = 0.15;
    s.start_column = 0;
    s.start_row = 0;
    s.seed = 45;
    mazes.push_back(s);
  }
  return mazes;
}

}  // namespace botlab::explore
