botlab_add_gtest(slam_integration_tests
  SOURCES slam_real_logs_test.cpp slam_program_test.cpp slam_outputs_test.cpp slam_threads_test.cpp
  LIBS botlab_slam_program botlab_logtools
  LABELS "integration;slam")

# Full SLAM on the Radish building logs (../shared/data/radish; skipped when absent).
botlab_add_gtest(slam_building_tests
  SOURCES slam_building_test.cpp
  LIBS botlab_slam_program botlab_logtools
  LABELS "integration;slam;building")

# Global localization: seeded random starts on the simulator, the real square log offline and live.
botlab_add_gtest(slam_global_localization_tests
  SOURCES global_localization_test.cpp
  LIBS botlab_sim_global_localization botlab_slam_program
  LABELS "integration;slam")

# Full SLAM on simulated runs (obstacle_slam, realistic noise): the issue's simulated target.
botlab_add_gtest(slam_sim_integration_tests
  SOURCES slam_sim_test.cpp
  LIBS botlab_slam_program botlab_sim_node
  LABELS "integration;slam;sim")
