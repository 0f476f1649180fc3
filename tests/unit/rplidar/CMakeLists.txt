# The RPLidar protocol library: codec round trips, the stream parser (resync, checksums,
# accounting), the revolution assembler and its ray timing, and a seeded random-corpus fuzz test.
botlab_add_gtest(rplidar_protocol_tests
  SOURCES protocol_test.cpp response_parser_test.cpp scan_assembler_test.cpp parser_fuzz_test.cpp
  LIBS botlab_rplidar_protocol
  LABELS "unit;rplidar")

# A libFuzzer target, only where the compiler is Clang (CI builds with GCC and has the seeded
# corpus test above instead). Not registered with ctest: run it by hand, see the driver README.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # The parser's own sources, so that they are instrumented for coverage too.
  set(rplidar_dir "${PROJECT_SOURCE_DIR}/botlab/drivers/rplidar")
  add_executable(rplidar_parser_libfuzzer libfuzzer_target.cpp
    "${rplidar_dir}/protocol.cpp" "${rplidar_dir}/response_parser.cpp" "${rplidar_dir}/scan_assembler.cpp")
  target_include_directories(rplidar_parser_libfuzzer PRIVATE "${PROJECT_SOURCE_DIR}")
  target_compile_options(rplidar_parser_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(rplidar_parser_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
else()
  message(STATUS "rplidar_parser_libfuzzer not built (needs Clang); the seeded-corpus test "
                 "RplidarParserFuzz in rplidar_protocol_tests fuzzes the same parsers")
endif()

# The emulated device's model (sim/rplidar) without a terminal.
botlab_add_gtest(rplidar_emulator_tests SOURCES emulator_test.cpp
  LIBS botlab_rplidar_emulator LABELS "unit;rplidar;sim")
