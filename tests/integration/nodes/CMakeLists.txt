# Each program live (its node behind the node layer's LcmNodeAdapter on memq://) against its
# offline twin on the same messages: slam --lcm-url vs slam --log on a real log, and the nodes
# of botlab explore and motion_controller on simulated time (MessageBus) vs live.
botlab_add_gtest(node_twin_tests
  SOURCES live_twins_test.cpp
  LIBS botlab_slam_program botlab_explore_runner
  LABELS "integration;nodes")
