# SLAM programs. The slam program's own parts (its command line, the offline run with its
# report, the live run, log evaluation) are a library so the programs, botlab-log's `rms` and the
# tests share them; the SLAM node itself is botlab_slam_node (botlab/nodes).
add_library(botlab_slam_program STATIC
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/global_localization_cli.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/localization_status.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/pose_log_rms.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/slam_cli.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/slam_live.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/slam_offline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slam_node/slam_report.cpp)
target_link_libraries(botlab_slam_program
  PUBLIC botlab_slam_node botlab_evaluation CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc)

add_executable(slam ${CMAKE_CURRENT_LIST_DIR}/slam_main.cpp)
target_link_libraries(slam PRIVATE botlab_slam_program)

# botlab-log rms and botlab-map compare (their sources are shared; the logic is here).
target_link_libraries(botlab-log PRIVATE botlab_slam_program)
target_link_libraries(botlab-map PRIVATE botlab_evaluation)

if(BOTLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(slam_benchmark ${CMAKE_CURRENT_LIST_DIR}/slam_node/bench/slam_benchmark.cpp)
  target_link_libraries(slam_benchmark PRIVATE botlab_slam_program benchmark::benchmark)
  target_compile_definitions(slam_benchmark PRIVATE BOTLAB_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
