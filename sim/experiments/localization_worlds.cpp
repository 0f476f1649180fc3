#include "sim/experiments/localization_worlds.hpp"

#include <cstdio>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "sim/lib/world_builder.hpp"

namespace botlab::sim::experiments {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string::size_type from = 0;
  while (true) {
    const auto at = s.find(sep, from);
    parts.push_back(s.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return parts;
    from = at + 1;
  }
}

[[noreturn]] void bad(const std::string& spec, const std::string& what) {
  throw std::invalid_argument("maze spec '" + spec + "': " + what +
                              " (expected COLUMNSxROWS:CORRIDOR_M:SEED[:LOOP_FRACTION], e.g. 7x7:0.5:101)");
}

template <class T>
T number(const std::string& spec, const std::string& text, const char* field) {
  std::size_t used = 0;
  T value{};
  try {
    if constexpr (std::is_same_v<T, double>) {
      value = std::stod(text, &used);
    } else {
      value = static_cast<T>(std::stoull(text, &used));
    }
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || text[0] == '-')
    bad(spec, std::string(field) + " '" + text + "' is not a number");
  return value;
}

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  std::string s = text;
  for (char& c : s) c = c == '.' ? 'p' : c;
  return s;
}

}  // namespace

explore::MazeSpec parse_maze_spec(const std::string& spec) {
  const std::vector<std::string> parts = split(spec, ':');
  if (parts.size() < 3 || parts.size() > 4) bad(spec, "3 or 4 parts separated by ':'");
  const std::vector<std::string> size = split(parts[0], 'x');
  if (size.size() != 2) bad(spec, "size '" + parts[0] + "' is not COLUMNSxROWS");
  explore::MazeSpec s;
  s.columns = static_cast<int>(number<unsigned long long>(spec, size[0], "columns"));
  s.rows = static_cast<int>(number<unsigned long long>(spec, size[1], "rows"));
  s.corridor_m = number<double>(spec, parts[1], "corridor");
  s.seed = number<uint64_t>(spec, parts[2], "seed");
  if (parts.size() == 4) s.loop_fraction = number<double>(spec, parts[3], "loop fraction");
  s.name = "maze_" + size[0] + "x" + size[1] + "_" + short_number(s.corridor_m) + "m_s" + parts[2] +
           (parts.size() == 4 ? "_l" + short_number(s.loop_fraction) : "");
  s.description = size[0] + " x " + size[1] + " maze cells, " + parts[1] + " m corridors, 0.1 m walls, seed " +
                  parts[2] + ", loop fraction " + std::to_string(s.loop_fraction).substr(0, 4);
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    bad(spec, e.what());
  }
  return s;
}

LocalizationWorld generated_maze(const std::string& spec) {
  const explore::MazeSpec s = parse_maze_spec(spec);
  explore::Maze maze = explore::generate_maze(s);
  return {s.name, s.description, std::move(maze.grid)};
}

LocalizationWorld symmetric_room() {
  constexpr double kWall = 0.1;
  GridBuilder b(4.4, 3.4, 0.05, {-2.2, -1.7}, 0);
  b.room({-2.0, -1.5}, {2.0, 1.5}, kWall);
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      b.fill_rect({sx * 1.0 - 0.2, sy * 0.7 - 0.2}, {sx * 1.0 + 0.2, sy * 0.7 + 0.2}, kWallOdds);
    }
    b.fill_rect({sx * 0.5 - 0.1, -0.3}, {sx * 0.5 + 0.1, 0.3}, kWallOdds);
  }
  return {"symmetric_room_4mx3m",
          "4 m x 3 m room, 0.1 m walls, boxes 0.4 x 0.4 m at (+-1.0, +-0.7), bars 0.2 x 0.6 m at (+-0.5, 0): "
          "mirror-symmetric about both axes, so every pose has a half-turned twin",
          b.grid()};
}

}  // namespace botlab::sim::experiments
