# Real BotLab data (../shared/data) through the format readers and the command-line tools.
botlab_add_gtest(real_data_tests
  SOURCES real_maps_test.cpp real_logs_test.cpp botlab_log_cli_test.cpp botlab_map_cli_test.cpp
  LIBS botlab_logtools
  LABELS "integration;logtools")
target_compile_definitions(real_data_tests PRIVATE
  BOTLAB_LOG_EXE="$<TARGET_FILE:botlab-log>"
  BOTLAB_MAP_EXE="$<TARGET_FILE:botlab-map>")
add_dependencies(real_data_tests botlab-log botlab-map)

# botlab-log import-carmen on the Radish logs (../shared/data/radish) and on damaged input.
botlab_add_gtest(carmen_import_tests
  SOURCES radish_import_test.cpp
  LIBS botlab_logtools
  LABELS "integration;logtools")
target_compile_definitions(carmen_import_tests PRIVATE BOTLAB_LOG_EXE="$<TARGET_FILE:botlab-log>")
add_dependencies(carmen_import_tests botlab-log)
