# LCM at the edge: channel registry, message type registry, log files, message <-> domain
# conversions. Algorithms never include these headers.
add_library(botlab_messages STATIC
  conversions.cpp
  lcm_delivery.cpp
  log_file.cpp
  message_types.cpp
  typed_message.cpp)
target_link_libraries(botlab_messages PUBLIC botlab_common botlab_lcmtypes PkgConfig::LCM)
