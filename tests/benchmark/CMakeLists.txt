# The benchmark tier: every benchmark program of the project, in one list. Each program is
# declared beside the code it measures (its module's bench/ folder); here it is built by the
# `benchmarks` target and registered with ctest under the label `benchmark`, which the default
# test presets exclude (timings on a shared machine are not pass/fail material):
#   cmake --build --preset release --target benchmarks
#   ctest --test-dir build/release -L benchmark --output-on-failure   # one: -R benchmark.planning_bench
# Each Google Benchmark program writes its numbers to build/.../tests/benchmark/NAME.json as well.
# A program missing from this list's targets stops the configure step.
set(botlab_google_benchmarks
  explore_cycle_bench     # botlab/explore/bench: one explorer map update at building scale
  planning_bench          # botlab/planning/bench: distance grid and A* on the BotLab problems
  rplidar_parser_bench    # botlab/drivers/rplidar/bench: RPLidar stream parser throughput
  sim_bench               # sim/bench: simulated seconds per wall second
  slam_benchmark          # botlab/apps/slam_node/bench: SLAM over the real sweep_drive_square log
  slam_stages_benchmark   # botlab/slam/bench: each stage of full SLAM on synthetic worlds
  viewer_benchmark)       # botlab/viewer/bench: frames per second of the renderer
add_custom_target(benchmarks)
foreach(bench IN LISTS botlab_google_benchmarks)
  if(NOT TARGET ${bench})
    message(FATAL_ERROR "benchmark ${bench} is listed in tests/benchmark/CMakeLists.txt but not declared")
  endif()
  add_dependencies(benchmarks ${bench})
  add_test(NAME benchmark.${bench}
           COMMAND ${bench} --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/${bench}.json --benchmark_out_format=json
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(benchmark.${bench} PROPERTIES LABELS benchmark RUN_SERIAL TRUE TIMEOUT 3600)
endforeach()

# rplidar_latency_report reads the logs of a driver run against the emulated RPLidar:
# scripts/experiments/rplidar_latency.sh runs the three programs (JSON per scan mode).
add_dependencies(benchmarks rplidar_latency_report rplidar_emulator rplidar_driver)
add_test(NAME benchmark.rplidar_latency
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/experiments/rplidar_latency.sh" "${CMAKE_CURRENT_BINARY_DIR}/rplidar_latency"
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(benchmark.rplidar_latency PROPERTIES LABELS benchmark RUN_SERIAL TRUE TIMEOUT 600
                     ENVIRONMENT "BOTLAB_BUILD=${PROJECT_BINARY_DIR}")
