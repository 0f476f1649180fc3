# Bringing the robot up (`botlab robot`): the configuration file, the process table with its
# restart policy, and the status line. No LCM here: the program (botlab/apps/botlab_robot.cpp)
# feeds the status from the robot's channels. See README.md.
find_package(tomlplusplus REQUIRED)
add_library(botlab_robot STATIC
  process_table.cpp
  restart_policy.cpp
  robot_config.cpp
  robot_status.cpp)
target_include_directories(botlab_robot PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_robot PUBLIC botlab_common PRIVATE tomlplusplus::tomlplusplus)
