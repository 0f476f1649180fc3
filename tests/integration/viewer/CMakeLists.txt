# botgui end to end: headless PNG / video of known synthetic logs checked pixel by pixel, bad
# input, a real BotLab log (skipped without ../shared/data), window mode without a display, and
# window mode under Xvfb (skipped without xvfb-run).
botlab_add_gtest(viewer_integration_tests
  SOURCES botgui_cli_test.cpp botgui_real_log_test.cpp botgui_window_test.cpp
  LIBS botlab_viewer_lcm botlab_logtools opencv_imgcodecs opencv_videoio
  LABELS integration viewer)
target_compile_definitions(viewer_integration_tests PRIVATE
  BOTGUI_EXE="$<TARGET_FILE:botgui>"
  BOTLAB_LOG_EXE="$<TARGET_FILE:botlab-log>")
add_dependencies(viewer_integration_tests botgui botlab-log)
