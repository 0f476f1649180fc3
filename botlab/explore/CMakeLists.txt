# Exploration (see README.md). botlab_explore: frontiers, path cost field, target choice, the
# exploration state machine, map-frame odometry, coverage of a true world, maze worlds; plain
# C++ on domain types, no LCM.
add_library(botlab_explore STATIC
  cost_field.cpp
  coverage.cpp
  explorer.cpp
  frontier_targets.cpp
  frontiers.cpp
  map_frame.cpp
  maze.cpp)
target_link_libraries(botlab_explore PUBLIC botlab_planning)

# LCM at the edge: the exploration node (messages <-> Explorer), its live-LCM adapter, and the
# map-frame path follower the in-process runner drives the simulator with.
add_library(botlab_explore_node STATIC
  node/exploration_node.cpp
  node/path_follower_node.cpp)
target_link_libraries(botlab_explore_node PUBLIC botlab_explore botlab_control botlab_messages)

# The in-process runner of `botlab explore`: simulator + SLAM node + exploration node + path
# follower on one simulated clock, its report and picture.
add_library(botlab_explore_runner STATIC
  runner/explore_run.cpp
  runner/message_bus.cpp
  runner/run_outputs.cpp)
target_link_libraries(botlab_explore_runner
  PUBLIC botlab_explore_node botlab_slam_node botlab_evaluation botlab_sim_node nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc)

# botlab-mazes: writes the project's maze worlds (data/worlds/mazes).
add_executable(botlab-mazes tools/make_mazes.cpp)
target_link_libraries(botlab-mazes PRIVATE botlab_explore CLI11::CLI11)
