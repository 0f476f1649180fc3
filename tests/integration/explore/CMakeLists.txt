# botlab explore end to end on the project's small maze, and the same nodes over memq://.
botlab_add_gtest(explore_integration_tests
  SOURCES botlab_explore_cli_test.cpp building_world_test.cpp explore_memq_test.cpp
  LIBS botlab_explore_runner botlab_slam_program
  LABELS integration explore)
target_compile_definitions(explore_integration_tests PRIVATE BOTLAB_EXE="$<TARGET_FILE:botlab>"
  BOTLAB_LOG_EXE="$<TARGET_FILE:botlab-log>" BOTLAB_SIM_WORLDS_EXE="$<TARGET_FILE:botlab-sim-worlds>")
add_dependencies(explore_integration_tests botlab botlab-log botlab-sim-worlds)
