# The node layer: the interface's three runners (live LCM adapter on memq://, the simulated-time
# bus, the log runner) and delivery of what a program published before it exits (tcpq:// to a
# hub on 127.0.0.1 in the test).
botlab_add_gtest(node_layer_unit_tests
  SOURCES node_layer_test.cpp lcm_delivery_test.cpp
  LIBS botlab_node_layer
  LABELS "unit;nodes")
