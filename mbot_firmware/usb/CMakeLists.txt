# mbot_usb: the firmware's USB device logic (descriptors, standard and CDC ACM requests, control
# transfer stages, double-buffered bulk endpoints, byte rings). Portable C11 with no register
# access: compiled for the host (unit tests in tests/unit/firmware) and by the RP2040 build,
# whose board layer (rp2040/src/usb.c) drives the controller with it.
add_library(mbot_usb STATIC
  src/bulk.c
  src/descriptors.c
  src/device.c
  src/ring.c)
target_include_directories(mbot_usb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(mbot_usb PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
