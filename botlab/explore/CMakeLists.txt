# Exploration (see README.md). botlab_explore: frontiers, path cost field, target choice, the
# exploration state machine, coverage of a true world, maze worlds; plain C++ on domain types,
# no LCM. Its node (messages <-> Explorer) is botlab_exploration_node, in botlab/nodes.
add_library(botlab_explore STATIC
  cost_field.cpp
  coverage.cpp
  explorer.cpp
  frontier_targets.cpp
  frontier_tour.cpp
  frontiers.cpp
  map_updates.cpp
  maze.cpp)
target_link_libraries(botlab_explore PUBLIC botlab_planning)

# The in-process runner of `botlab explore`: simulator + SLAM node + exploration node + path
# follower on one simulated clock (botlab/nodes' MessageBus), its report and picture.
add_library(botlab_explore_runner STATIC
  runner/explore_run.cpp
  runner/run_outputs.cpp)
target_link_libraries(botlab_explore_runner
  PUBLIC botlab_exploration_node botlab_motion_nodes botlab_slam_node botlab_evaluation botlab_sim_node nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc)

# botlab-mazes: writes the project's maze worlds (data/worlds/mazes).
add_executable(botlab-mazes tools/make_mazes.cpp)
target_link_libraries(botlab-mazes PRIVATE botlab_explore CLI11::CLI11)

# explore_cycle_bench: one map update at building scale (bench/explore_cycle_bench.cpp).
if(BOTLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(explore_cycle_bench bench/explore_cycle_bench.cpp)
  target_link_libraries(explore_cycle_bench PRIVATE botlab_explore botlab_sim botlab_slam benchmark::benchmark)
endif()
