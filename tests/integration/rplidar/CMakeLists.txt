# The RPLidar driver end to end: the emulated device on a pseudo-terminal, the driver, LCM on
# memq:// in one process (faults injected between steps), and the two programs as a user runs
# them (the driver's LCM on file://, compared with the emulator's truth log).
botlab_add_gtest(rplidar_loop_test SOURCES rplidar_loop_test.cpp truth_match.cpp
                 LIBS botlab_rplidar_node botlab_rplidar_emulator LABELS "integration;rplidar")
botlab_add_gtest(rplidar_cli_test SOURCES rplidar_cli_test.cpp truth_match.cpp
                 LIBS botlab_rplidar_node botlab_rplidar_emulator LABELS "integration;rplidar")
add_dependencies(rplidar_cli_test rplidar_driver rplidar_emulator)
target_compile_definitions(rplidar_cli_test PRIVATE
  RPLIDAR_DRIVER_EXE="$<TARGET_FILE:rplidar_driver>"
  RPLIDAR_EMULATOR_EXE="$<TARGET_FILE:rplidar_emulator>")
