# The RPLidar protocol library: codec round trips, the stream parser (resync, checksums,
# accounting), the revolution assembler and its ray timing, and a seeded random-corpus fuzz test.
botlab_add_gtest(rplidar_protocol_tests
  SOURCES protocol_test.cpp response_parser_test.cpp scan_assembler_test.cpp parser_fuzz_test.cpp
  LIBS botlab_rplidar_protocol
  LABELS "unit;rplidar")

# A libFuzzer target, only where the compiler is Clang (CI builds with GCC and has the seeded
# corpus test above instead). Not registered with ctest: run it by hand, see the driver README.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_executable(rplidar_parser_libfuzzer libfuzzer_target.cpp)
  target_link_libraries(rplidar_parser_libfuzzer PRIVATE botlab_rplidar_protocol)
  target_compile_options(rplidar_parser_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(rplidar_parser_libfuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
