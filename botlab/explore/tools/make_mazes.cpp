// botlab-mazes: writes the project's maze worlds (botlab/explore/maze.cpp, project_mazes()) as
// BotLab .map files: `botlab-mazes --out-dir data/worlds/mazes` regenerates the committed files
// byte for byte.
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "botlab/common/map_file.hpp"
#include "botlab/explore/maze.hpp"

int main(int argc, char** argv) {
  CLI::App app{"botlab-mazes: write the project's maze worlds (.map)"};
  std::string out_dir;
  app.add_option("--out-dir", out_dir, "Directory for NAME.map (created)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out_dir);
    for (const botlab::explore::MazeSpec& spec : botlab::explore::project_mazes()) {
      const botlab::explore::Maze maze = botlab::explore::generate_maze(spec);
      const std::string path = (std::filesystem::path(out_dir) / (spec.name + ".map")).string();
      botlab::write_map_file(maze.grid, path);
      std::cout << path << ": " << maze.grid.width() << " x " << maze.grid.height() << " cells, " << maze.dead_ends
                << " dead ends, " << maze.loops << " loops; start 0,0,0; " << spec.description << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "botlab-mazes: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
