# The RPLidar driver: botlab_rplidar_protocol is the protocol (codec, stream parser, revolution
# assembler; no I/O, no LCM), botlab_rplidar_link the serial device and the driver's state machine
# (no LCM), botlab_rplidar_node the LCM publisher. The program is botlab/apps/rplidar_driver.cpp.
# See README.md.
add_library(botlab_rplidar_protocol STATIC
  protocol.cpp
  response_parser.cpp
  scan_assembler.cpp)
target_include_directories(botlab_rplidar_protocol PUBLIC "${PROJECT_SOURCE_DIR}")
# Header-only use of botlab/common (time.hpp): nothing to link.

add_library(botlab_rplidar_link STATIC
  driver_link.cpp
  driver_stats.cpp
  serial_device.cpp)
target_link_libraries(botlab_rplidar_link PUBLIC botlab_rplidar_protocol)

# The LCM edge: revolutions as lidar_t.
add_library(botlab_rplidar_node STATIC lidar_node.cpp)
target_link_libraries(botlab_rplidar_node PUBLIC botlab_rplidar_link botlab_messages)

if(BOTLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
