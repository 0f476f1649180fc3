botlab_add_gtest(sim_unit_tests
  SOURCES
    collision_test.cpp
    encoder_model_test.cpp
    firmware_sil_test.cpp
    grid_ray_test.cpp
    imu_model_test.cpp
    log_world_test.cpp
    lidar_model_test.cpp
    motor_model_test.cpp
    node_test.cpp
    noise_presets_test.cpp
    rtr_source_test.cpp
    scripts_test.cpp
    simulation_test.cpp
    slip_model_test.cpp
    world_test.cpp
  LIBS botlab_sim botlab_sim_node botlab_sim_log_world
  LABELS unit sim)
