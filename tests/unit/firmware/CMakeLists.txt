# Host unit tests of the portable firmware core (mbot_firmware/core). Each test checks a
# property (settles, closes, recovers, rejects), not a golden number.
botlab_add_gtest(fw_lowpass_test SOURCES lowpass_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_calibration_test SOURCES calibration_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_wheel_controller_test SOURCES wheel_controller_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_encoder_test SOURCES encoder_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_odometry_test SOURCES odometry_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_kinematics_test SOURCES kinematics_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
botlab_add_gtest(fw_watchdog_test SOURCES watchdog_test.cpp
                 LIBS mbot_core LABELS "unit;firmware")
# The USB device logic (mbot_firmware/usb): descriptors, requests, bulk endpoints, rings.
botlab_add_gtest(fw_usb_device_test SOURCES usb_device_test.cpp
                 LIBS mbot_usb LABELS "unit;firmware")
botlab_add_gtest(fw_usb_bulk_ring_test SOURCES usb_bulk_ring_test.cpp
                 LIBS mbot_usb LABELS "unit;firmware")
# The BHI160B host interface (mbot_firmware/app: patch header, upload, FIFO parsing) against a
# fake chip.
botlab_add_gtest(fw_bhi160b_test SOURCES bhi160b_test.cpp
                 LIBS mbot_fw_app LABELS "unit;firmware")
# The firmware application (mbot_firmware/app) and the image tools (mbot_firmware/tools).
add_subdirectory(app)
