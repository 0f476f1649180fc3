# `botlab robot`'s library: the configuration file, the restart policy and the process table
# (real child processes: sh, sleep), the status line.
botlab_add_gtest(robot_unit_tests
  SOURCES robot_config_test.cpp supervisor_test.cpp robot_status_test.cpp
  LIBS botlab_robot
  LABELS "unit;robot")
