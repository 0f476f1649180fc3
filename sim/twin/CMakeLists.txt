# `botlab twin`'s pieces without LCM: the robot's true pose over host time (shared with the
# embedded lidar emulator's thread), the helper processes (the emulated board, the LCM hub) and
# the report's measures. The program is botlab/apps/robot/botlab_twin.cpp. See README.md.
add_library(botlab_twin STATIC
  helper_process.cpp
  truth_track.cpp
  twin_report.cpp)
target_include_directories(botlab_twin PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_twin PUBLIC botlab_common botlab_evaluation)
