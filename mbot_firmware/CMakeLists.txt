# Portable firmware control core: C11, float-only, no heap, no hardware access. Linked unchanged
# into the RP2040 firmware, the simulator and the host unit tests. Warning flags come from the
# top-level policy (cmake/BotlabWarnings.cmake), not from here.
add_library(mbot_core STATIC
  core/src/calibration.c
  core/src/common.c
  core/src/encoder.c
  core/src/gyrodometry.c
  core/src/kinematics.c
  core/src/lowpass.c
  core/src/odometry.c
  core/src/watchdog.c
  core/src/wheel_controller.c)
target_include_directories(mbot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
set_target_properties(mbot_core PROPERTIES
  C_STANDARD 11
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
if(NOT CMAKE_CROSSCOMPILING)
  # The simulator may link the core into a shared library; bare metal wants no PIC.
  set_target_properties(mbot_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(mbot_core PUBLIC m)
endif()

# Host <-> firmware serial protocol: shared C11 code, built here for the host (bridge, tests) and
# by the RP2040 build for the target.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/protocol/CMakeLists.txt")
  add_subdirectory(protocol)
endif()

# USB device logic (descriptors, requests, bulk endpoints), shared by host tests and the RP2040.
add_subdirectory(usb)

# The RP2040 firmware image: a separate cross-compiled CMake project (rp2040/), driven from the
# host build when arm-none-eabi-gcc is installed.
if(NOT CMAKE_CROSSCOMPILING AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/rp2040/host.cmake")
  include("${CMAKE_CURRENT_SOURCE_DIR}/rp2040/host.cmake")
endif()
