# Simulated seconds per wall second, and where the time goes (physics, lidar, logging).
# Run by hand (see ../README.md) or with every benchmark by `ctest -L benchmark`
# (tests/benchmark); timings on shared machines are not pass/fail material.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE botlab_sim_node benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE
  BOTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BOTLAB_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
