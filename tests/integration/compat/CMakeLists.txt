# mbot_compat end to end: simulator logs translated both ways and replayed in slam / botlab-log;
# live over memq:// with both directions on one LCM.
botlab_add_gtest(compat_integration_tests
  SOURCES mbot_compat_log_test.cpp mbot_compat_live_test.cpp mbot_robot_profile_test.cpp
  LIBS botlab_messages botlab_compat_node
  LABELS "integration;compat")
target_compile_definitions(compat_integration_tests PRIVATE
  BOTLAB_SIM_EXE="$<TARGET_FILE:botlab-sim>"
  BOTLAB_COMPAT_EXE="$<TARGET_FILE:mbot_compat>"
  BOTLAB_SLAM_EXE="$<TARGET_FILE:slam>"
  BOTLAB_LOG_EXE="$<TARGET_FILE:botlab-log>"
  BOTLAB_GUI_EXE="$<TARGET_FILE:botgui>"
  BOTLAB_ROBOT_EXE="$<TARGET_FILE:botlab>")
add_dependencies(compat_integration_tests botlab-sim mbot_compat slam botlab-log botgui botlab motion_controller)
