botlab_add_gtest(slam_unit_tests
  SOURCES
    action_model_test.cpp
    gyro_odometry_test.cpp
    local_constraints_test.cpp
    loop_closure_test.cpp
    occupancy_mapper_test.cpp
    particle_filter_test.cpp
    pose_history_test.cpp
    range_noise_test.cpp
    scan_projection_test.cpp
    sensor_model_test.cpp
    slam_core_test.cpp
  LIBS botlab_slam botlab_evaluation
  LABELS "unit;slam")

# Global localization: the convergence test, KLD-sampling, tempering, roughening, free space;
# the hypotheses (modes, look-alike places, particles at rivals).
botlab_add_gtest(slam_global_localization_unit_tests
  SOURCES global_localization_test.cpp hypotheses_test.cpp
  LIBS botlab_slam
  LABELS "unit;slam")

# Scan matching, the map's growth and the field's local updates.
botlab_add_gtest(slam_matching_unit_tests
  SOURCES scan_matcher_test.cpp likelihood_field_update_test.cpp
  LIBS botlab_slam
  LABELS "unit;slam")

# When the map is published: the period, the byte budget, the final map of an offline run.
botlab_add_gtest(slam_map_schedule_unit_tests
  SOURCES map_schedule_test.cpp
  LIBS botlab_slam_node
  LABELS "unit;slam")

# The particle filter's threads: bit-identical results for any thread count, the SSE2 sum.
botlab_add_gtest(slam_parallel_unit_tests
  SOURCES parallel_filter_test.cpp
  LIBS botlab_slam
  LABELS "unit;slam")
