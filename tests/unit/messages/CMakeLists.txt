botlab_add_gtest(messages_tests
  SOURCES fingerprint_test.cpp log_file_test.cpp
  LIBS botlab_messages
  LABELS "unit;messages")

# lcmtypes/mbot_lcm_msgs against LCM's generator run on the unchanged definitions at test time.
find_program(BOTLAB_PYTHON3 python3 REQUIRED)
botlab_add_gtest(mbot_lcm_msgs_tests
  SOURCES mbot_lcm_msgs_test.cpp
  LIBS botlab_lcmtypes nlohmann_json::nlohmann_json
  LABELS "unit;messages")
target_compile_definitions(mbot_lcm_msgs_tests PRIVATE BOTLAB_LCM_GEN="${LCM_GEN}" BOTLAB_PYTHON3="${BOTLAB_PYTHON3}")
