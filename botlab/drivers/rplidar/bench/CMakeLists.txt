# Programs to run by hand (see ../README.md) or with every benchmark by `ctest -L benchmark`
# (tests/benchmark); timings on shared machines are not pass/fail material.
#   rplidar_parser_bench: bytes per second through the parser and assembler (Google Benchmark).
#   rplidar_latency_report: scan rate and scan-end-to-publish latency from a driver's file:// log
#   and the emulator's truth log (scripts/experiments/rplidar_latency.sh runs both programs).
find_package(benchmark REQUIRED)
add_executable(rplidar_parser_bench parser_bench.cpp)
target_link_libraries(rplidar_parser_bench PRIVATE botlab_rplidar_protocol benchmark::benchmark)

add_executable(rplidar_latency_report latency_report.cpp)
target_link_libraries(rplidar_latency_report PRIVATE botlab_messages CLI11::CLI11 nlohmann_json::nlohmann_json)
