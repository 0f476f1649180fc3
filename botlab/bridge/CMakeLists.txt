# Host end of the serial link to the MBot firmware.
#   botlab_bridge: the device, reconnects, framing, time sync and link statistics (no LCM).
#   botlab_bridge_node: the relay between that link and LCM.
add_library(botlab_bridge STATIC
  device_discovery.cpp
  firmware_link.cpp
  link_stats.cpp
  reconnect_backoff.cpp
  serial_port.cpp)
target_include_directories(botlab_bridge PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_bridge PUBLIC mbot_protocol)

add_library(botlab_bridge_node STATIC bridge_node.cpp)
target_link_libraries(botlab_bridge_node PUBLIC botlab_bridge botlab_messages)
