# Exploration programs: `botlab explore` (everything in one process on simulated time) and
# `exploration` (the exploration node on a live LCM). Libraries in botlab/explore. The `botlab`
# umbrella's other subcommands add their sources in their own fragments (robot.cmake).
add_executable(botlab ${CMAKE_CURRENT_LIST_DIR}/botlab_main.cpp ${CMAKE_CURRENT_LIST_DIR}/botlab_explore.cpp)
target_link_libraries(botlab PRIVATE botlab_explore_runner CLI11::CLI11)

add_executable(exploration ${CMAKE_CURRENT_LIST_DIR}/exploration.cpp)
target_link_libraries(exploration PRIVATE botlab_exploration_node CLI11::CLI11)
