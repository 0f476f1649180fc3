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

# data/robot/mbot.toml: botlab robot's configuration for a stock current MBot.
botlab_add_gtest(compat_robot_profile_tests
  SOURCES mbot_robot_profile_test.cpp
  LIBS botlab_robot
  LABELS "unit;compat")
target_compile_definitions(compat_robot_profile_tests PRIVATE BOTLAB_COMPAT_EXE="$<TARGET_FILE:mbot_compat>")
add_dependencies(compat_robot_profile_tests mbot_compat)
