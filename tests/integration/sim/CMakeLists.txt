botlab_add_gtest(sim_integration_tests
  SOURCES
    botlab_sim_cli_test.cpp
    experiments_test.cpp
    lcm_motion_controller_test.cpp
  LIBS botlab_messages botlab_sim_node botlab_sim_experiments botlab_motion_nodes
  LABELS integration sim)
target_compile_definitions(sim_integration_tests PRIVATE
  BOTLAB_SIM_EXE="$<TARGET_FILE:botlab-sim>"
  BOTLAB_SIM_EXPERIMENT_EXE="$<TARGET_FILE:botlab-sim-experiment>"
  BOTLAB_SIM_WORLDS_EXE="$<TARGET_FILE:botlab-sim-worlds>")
add_dependencies(sim_integration_tests botlab-sim botlab-sim-experiment botlab-sim-worlds)
