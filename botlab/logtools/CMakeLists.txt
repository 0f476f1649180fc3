# The work behind `botlab-log`: summaries, CSV export, map extraction, cutting, CARMEN import.
add_subdirectory(carmen)
add_library(botlab_logtools STATIC
  carmen/carmen_import.cpp
  csv_export.cpp
  log_cut.cpp
  log_map.cpp
  log_summary.cpp)
target_link_libraries(botlab_logtools PUBLIC botlab_messages botlab_carmen nlohmann_json::nlohmann_json)
