# The 2D kinematic simulator. botlab_sim: world, robot, sensors, collisions, the firmware core in
# the loop, the sim loop; plain C++ types, no LCM. botlab_sim_node: outputs to LCM messages (log
# or live) and command sources from LCM. botlab-sim: the command. See README.md.
find_package(ccd REQUIRED)

add_library(botlab_sim STATIC
  lib/collision.cpp
  lib/commands.cpp
  lib/encoder_model.cpp
  lib/firmware_sil.cpp
  lib/grid_ray.cpp
  lib/imu_model.cpp
  lib/lidar_model.cpp
  lib/motor_model.cpp
  lib/noise_presets.cpp
  lib/project_worlds.cpp
  lib/robot_body.cpp
  lib/rtr_source.cpp
  lib/scripts.cpp
  lib/slip_model.cpp
  lib/simulation.cpp
  lib/waypoints_file.cpp
  lib/world.cpp
  lib/world_builder.cpp)
target_include_directories(botlab_sim PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_sim PUBLIC botlab_common botlab_control mbot_core mbot_fw_app PRIVATE ccd)

add_library(botlab_sim_node STATIC
  node/command_log.cpp
  node/lcm_command_source.cpp
  node/message_observer.cpp
  node/sim_messages.cpp)
target_link_libraries(botlab_sim_node PUBLIC botlab_sim botlab_messages)

add_executable(botlab-sim
  app/botlab_sim.cpp
  app/cli_options.cpp
  app/run_control.cpp)
target_link_libraries(botlab-sim PRIVATE botlab_sim_node CLI11::CLI11)

# Worlds drawn from a log's scans at its true poses (tools/log_world.hpp): SLAM's occupancy mapper.
add_library(botlab_sim_log_world STATIC tools/log_world.cpp)
target_include_directories(botlab_sim_log_world PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_sim_log_world PUBLIC botlab_common botlab_slam)

add_executable(botlab-sim-worlds tools/make_worlds.cpp)
target_link_libraries(botlab-sim-worlds PRIVATE botlab_sim botlab_sim_log_world botlab_slam_node botlab_planning
                      CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgproc)

if(BOTLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The report's experiments (scripts/experiments): the runs and their measures, and the program
# that writes their logs, CSV series and JSON numbers.
add_library(botlab_sim_experiments STATIC
  experiments/body_step_experiment.cpp
  experiments/calibration_experiment.cpp
  experiments/experiment_support.cpp
  experiments/gyrodometry_experiment.cpp
  experiments/rtr_experiments.cpp
  experiments/wheel_step_experiment.cpp)
target_link_libraries(botlab_sim_experiments PUBLIC botlab_sim)

# Global localization on random starts (SLAM in the loop, A* routes): its own library, since it
# needs botlab_slam and botlab_planning, which the other experiments do not.
add_library(botlab_sim_global_localization STATIC experiments/global_localization_experiment.cpp
  experiments/localization_worlds.cpp)
target_link_libraries(botlab_sim_global_localization
  PUBLIC botlab_sim_experiments botlab_slam botlab_evaluation botlab_planning botlab_explore nlohmann_json::nlohmann_json)

add_executable(botlab-sim-experiment
  experiments/botlab_sim_experiment.cpp
  experiments/experiment_outputs.cpp)
target_link_libraries(botlab-sim-experiment PRIVATE botlab_sim_experiments botlab_sim_global_localization
                      botlab_sim_node CLI11::CLI11 nlohmann_json::nlohmann_json)

# The emulated RPLidar on a pseudo-terminal (rplidar_emulator).
add_subdirectory(rplidar)

# `botlab twin`: the robot's programs against the emulated board and lidar (twin/README.md).
add_subdirectory(twin)
