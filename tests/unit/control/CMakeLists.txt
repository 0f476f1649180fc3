botlab_add_gtest(control_tests
  SOURCES rtr_controller_test.cpp scan_guard_test.cpp
  LIBS botlab_control
  LABELS "unit;control")
