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
# The Xvfb tests take turns: `xvfb-run -a` picks a free display number, but two started at the
# same moment can pick the same one.
set(xvfb_lock_file "${CMAKE_CURRENT_BINARY_DIR}/viewer_xvfb_lock.cmake")
file(WRITE "${xvfb_lock_file}"
  "foreach(t IN LISTS viewer_integration_tests_TESTS)\n"
  "  if(t MATCHES \"^BotguiWindow[.]\")\n"
  "    set_tests_properties(\${t} PROPERTIES RESOURCE_LOCK xvfb)\n"
  "  endif()\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${xvfb_lock_file}")
