botlab_add_gtest(control_node_tests
  SOURCES motion_controller_node_test.cpp
  LIBS botlab_motion_nodes
  LABELS "integration;control")

botlab_add_gtest(fused_motion_controller_tests
  SOURCES fused_motion_controller_test.cpp
  LIBS botlab_motion_nodes
  LABELS "integration;control")
