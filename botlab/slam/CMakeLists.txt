# SLAM: scans, occupancy mapping, action and sensor models, particle filter, the processing
# core. Plain C++ on domain types; no LCM (the node layer converts messages).
add_library(botlab_slam STATIC
  action_model.cpp
  global_localization.cpp
  gyro_odometry.cpp
  hypothesis_tracker.cpp
  improved_proposal.cpp
  lidar_scan.cpp
  localization_confidence.cpp
  look_alikes.cpp
  local_constraints.cpp
  loop_closure.cpp
  map_schedule.cpp
  occupancy_mapper.cpp
  parallel_loop.cpp
  particle_filter.cpp
  pose_graph.cpp
  pose_history.cpp
  pose_hypotheses.cpp
  range_noise.cpp
  scan_matcher.cpp
  scan_projection.cpp
  sensor_model.cpp
  slam_core.cpp)
find_package(TBB REQUIRED)  # the particle filter's threads (Debian libtbb-dev)
target_link_libraries(botlab_slam PUBLIC botlab_common Eigen3::Eigen PRIVATE opencv_imgproc Ceres::ceres TBB::tbb)

# Per-stage speed of full SLAM on seeded synthetic worlds (no data needed); results in README.md,
# "Stage benchmarks".
if(BOTLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(slam_stages_benchmark bench/slam_stages_benchmark.cpp)
  target_link_libraries(slam_stages_benchmark PRIVATE botlab_slam benchmark::benchmark)
  target_include_directories(slam_stages_benchmark PRIVATE ${PROJECT_SOURCE_DIR})  # tests/support
endif()
