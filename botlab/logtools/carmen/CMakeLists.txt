# CARMEN text logs (the Radish data sets): reading (plain or gzip, through zlib), timestamp
# repair, synthesized odometry and the conversion into BotLab's domain types. No LCM here;
# the LCM writing (carmen_import.cpp) is part of botlab_logtools.
find_package(ZLIB REQUIRED)
add_library(botlab_carmen STATIC
  carmen_conversion.cpp
  carmen_log.cpp
  line_reader.cpp
  odometry_noise.cpp
  timestamp_repair.cpp)
target_link_libraries(botlab_carmen PUBLIC botlab_common PRIVATE ZLIB::ZLIB)
