// botlab: the project's umbrella command, one subcommand per job (botlab_commands.hpp):
// `botlab explore` (everything on simulated time), `botlab robot` (bring the robot's programs up
// and supervise them), `botlab twin` (the same programs against the emulated board and lidar).
#include "botlab/apps/botlab_commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"botlab: the BotLab robot stack's commands"};
  app.require_subcommand(1);
  const std::function<int()> commands[] = {botlab::cli::add_explore_command(app), botlab::cli::add_robot_command(app),
                                           botlab::cli::add_twin_command(app)};
  CLI11_PARSE(app, argc, argv);
  for (const auto& run : commands) {
    const int status = run();
    if (status >= 0) return status;
  }
  return 2;
}
