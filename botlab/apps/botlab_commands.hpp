#pragma once
// The subcommands of `botlab` (botlab_main.cpp), one file each. add_X_command registers the
// subcommand and its options on the app and returns what runs it: the exit status when it was
// the subcommand parsed, -1 otherwise.
#include <functional>

#include <CLI/CLI.hpp>

namespace botlab::cli {

std::function<int()> add_explore_command(CLI::App& app);  // botlab_explore.cpp
std::function<int()> add_robot_command(CLI::App& app);    // robot/botlab_robot.cpp
std::function<int()> add_twin_command(CLI::App& app);     // robot/botlab_twin.cpp

}  // namespace botlab::cli
