# Planning: obstacle distance grid, A*, path simplification and checks, the planner test
# harness. Plain C++ types only (no LCM).
add_library(botlab_planning STATIC
  astar.cpp
  astar_harness.cpp
  clearance.cpp
  disambiguation_viewpoint.cpp
  distance_grid.cpp
  path_simplify.cpp
  poses_file.cpp
  sample_stats.cpp)
target_link_libraries(botlab_planning PUBLIC botlab_common)

if(BOTLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
