# botlab/compat: the translation between BotLab's 2017 messages and the current MBot's, no LCM.
botlab_add_gtest(compat_unit_tests
  SOURCES translation_test.cpp echo_filter_test.cpp
  LIBS botlab_compat
  LABELS "unit;compat")

# The mbot_compat node (botlab/nodes): routing and echo suppression on the simulated-time bus.
botlab_add_gtest(compat_node_unit_tests
  SOURCES mbot_compat_node_test.cpp
  LIBS botlab_compat_node
  LABELS "unit;compat")
