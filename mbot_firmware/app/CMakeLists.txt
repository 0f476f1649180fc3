# Portable firmware logic (C11, no registers): FRAM record, loop timing, LED codes, the BHI160B
# host interface (bhi160b*.c, over a bus interface the board implements), the drive loop,
# calibration mode, message assembly and frame dispatch (firmware.c), which reaches the
# hardware only through the link-time seam board.h. Built for the host (unit tests in
# tests/unit/firmware/app, with a fake board) and, unchanged, by the RP2040 cross build
# (mbot_firmware/rp2040). Needs the mbot_core and mbot_protocol targets.
include(${CMAKE_CURRENT_LIST_DIR}/codec.cmake)

add_library(mbot_fw_app STATIC
  src/bhi160b.c
  src/bhi160b_protocol.c
  src/calib_record.c
  src/calib_store.c
  src/calib_sweep.c
  src/console.c
  src/drive.c
  src/firmware.c
  src/led_pattern.c
  src/loop_timing.c
  src/quadrature.c
  src/telemetry.c)
target_include_directories(mbot_fw_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mbot_fw_app PUBLIC mbot_core mbot_protocol mbot_fw_codec)
set_target_properties(mbot_fw_app PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                             C_EXTENSIONS OFF)
