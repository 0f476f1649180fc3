# MBot RP2040 firmware: a cross-compiled CMake project of its own.
#   cmake -S mbot_firmware/rp2040 -B build/rp2040 \
#         -DCMAKE_TOOLCHAIN_FILE=mbot_firmware/rp2040/cmake/arm-none-eabi.cmake
#   cmake --build build/rp2040        -> mbot_firmware.elf / .bin / .uf2 and mbot_firmware.size.txt
# The top-level build runs this automatically when arm-none-eabi-gcc is installed (host.cmake).
# The portable core (../core), protocol (../protocol) and firmware logic (../app) are compiled
# unchanged for the target; only src/ touches registers.
cmake_minimum_required(VERSION 3.20)
project(mbot_firmware_rp2040 VERSION 0.1.0 LANGUAGES C ASM)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "mbot_firmware/rp2040 is a cross build: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/arm-none-eabi.cmake")
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel)
endif()
set(MBOT_FW_DIR "${CMAKE_CURRENT_SOURCE_DIR}/..")

# The project's one warnings policy, and warnings are errors for the firmware (always), plus the
# float rule of the core: no silent double arithmetic on an FPU-less M0+.
include(${MBOT_FW_DIR}/../cmake/BotlabWarnings.cmake)
add_compile_options(-Werror "$<$<COMPILE_LANGUAGE:C>:-Wdouble-promotion>")

# Host tools (boot2 CRC, UF2), built with the host compiler as a nested project.
include(ExternalProject)
set(MBOT_TOOLS_BIN "${CMAKE_CURRENT_BINARY_DIR}/host-tools")
ExternalProject_Add(mbot_host_tools
  SOURCE_DIR "${MBOT_FW_DIR}/tools"
  BINARY_DIR "${MBOT_TOOLS_BIN}"
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS "${MBOT_TOOLS_BIN}/mbot-boot2-patch" "${MBOT_TOOLS_BIN}/mbot-uf2conv")
set(MBOT_BOOT2_PATCH "${MBOT_TOOLS_BIN}/mbot-boot2-patch")
set(MBOT_UF2CONV "${MBOT_TOOLS_BIN}/mbot-uf2conv")

# boot2: assembled and linked alone at its SRAM address, turned into raw bytes, CRC-patched.
add_executable(boot2 boot2/boot2_03h.S)
set_target_properties(boot2 PROPERTIES SUFFIX ".elf"
  LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/boot2/boot2.ld")
target_link_options(boot2 PRIVATE -nostdlib -T "${CMAKE_CURRENT_SOURCE_DIR}/boot2/boot2.ld")
set(BOOT2_RAW "${CMAKE_CURRENT_BINARY_DIR}/boot2_raw.bin")
set(BOOT2_PATCHED "${CMAKE_CURRENT_BINARY_DIR}/boot2_patched.bin")
add_custom_command(OUTPUT "${BOOT2_PATCHED}"
  COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:boot2> "${BOOT2_RAW}"
  COMMAND "${MBOT_BOOT2_PATCH}" "${BOOT2_RAW}" "${BOOT2_PATCHED}"
  DEPENDS boot2 mbot_host_tools
  COMMENT "boot2: raw code -> 256-byte image with CRC32")
add_custom_target(boot2_image DEPENDS "${BOOT2_PATCHED}")

# The libraries, exactly as the host builds them (mbot_core, mbot_protocol, then the app).
add_subdirectory(${MBOT_FW_DIR} mbot_firmware)
add_subdirectory(${MBOT_FW_DIR}/app app)

add_executable(mbot_firmware
  src/board_seam.c
  src/clocks.c
  src/cycles.c
  src/encoders.c
  src/fram.c
  src/gpio.c
  src/i2c.c
  src/imu.c
  src/led.c
  src/main.c
  src/motors.c
  src/nvic.c
  src/resets.c
  src/startup.c
  src/timer.c
  src/uart.c
  src/usb.c
  boot2/boot2_image.S)
set_target_properties(mbot_firmware PROPERTIES SUFFIX ".elf"
  LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/memmap.ld")
add_dependencies(mbot_firmware boot2_image)
set_source_files_properties(boot2/boot2_image.S PROPERTIES
  OBJECT_DEPENDS "${BOOT2_PATCHED}"
  COMPILE_OPTIONS "-Wa,-I${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(mbot_firmware PRIVATE mbot_fw_app mbot_usb mbot_protocol mbot_core mbot_fw_codec m)
target_link_options(mbot_firmware PRIVATE
  -T "${CMAKE_CURRENT_SOURCE_DIR}/memmap.ld"
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/mbot_firmware.map
  -Wl,--print-memory-usage)

# ELF -> BIN -> UF2, and the size report.
add_custom_command(TARGET mbot_firmware POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:mbot_firmware> mbot_firmware.bin
  COMMAND "${MBOT_UF2CONV}" mbot_firmware.bin mbot_firmware.uf2 0x10000000
  COMMAND "${MBOT_UF2CONV}" --check mbot_firmware.uf2
  COMMAND ${CMAKE_COMMAND} -DSIZE_TOOL=${CMAKE_SIZE} -DELF=$<TARGET_FILE:mbot_firmware>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mbot_firmware.size.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/size_report.cmake
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  BYPRODUCTS mbot_firmware.bin mbot_firmware.uf2 mbot_firmware.size.txt
  COMMENT "mbot_firmware: BIN, UF2 and size report")
