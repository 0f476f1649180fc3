# Host unit tests of the firmware's portable logic (mbot_firmware/app) and of the image tools
# (mbot_firmware/tools). The firmware test links a fake board (fake_board.cpp) through the
# link-time seam mbot_app/board.h.
botlab_add_gtest(fw_image_formats_test SOURCES image_formats_test.cpp
                 LIBS mbot_image_formats LABELS "unit;firmware")
botlab_add_gtest(fw_calib_record_test SOURCES calib_record_test.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
botlab_add_gtest(fw_timing_led_quadrature_test SOURCES timing_led_quadrature_test.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
botlab_add_gtest(fw_drive_sweep_test SOURCES drive_sweep_test.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
botlab_add_gtest(fw_firmware_app_test SOURCES firmware_test.cpp fake_board.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
botlab_add_gtest(fw_console_test SOURCES console_test.cpp fake_board.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
# mbot-bhi160b-patch on a Bosch-style C array, a raw image and damaged inputs.
add_test(NAME fw_bhi160b_patch_tool
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:mbot-bhi160b-patch>
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bhi160b_patch_tool_scratch
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bhi160b_patch_tool_test.cmake)
set_tests_properties(fw_bhi160b_patch_tool PROPERTIES LABELS "unit;firmware")
