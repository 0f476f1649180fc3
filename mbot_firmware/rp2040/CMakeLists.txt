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
  BUILD_BYPRODUCTS "${MBOT_TOOLS_BIN}/mbot-boot2-patch" "${MBOT_TOOLS_BIN}/mbot-uf2conv"
                   "${MBOT_TOOLS_BIN}/mbot-bhi160b-patch")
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

# The board layer and boot2, compiled once for every image below.
add_library(mbot_fw_board OBJECT
  src/board_seam.c
  src/clocks.c
  src/cycles.c
  src/encoders.c
  src/fram.c
  src/gpio.c
  src/i2c.c
  src/imu.c
  src/imus.c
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
add_dependencies(mbot_fw_board boot2_image)
set_source_files_properties(boot2/boot2_image.S PROPERTIES
  OBJECT_DEPENDS "${BOOT2_PATCHED}"
  COMPILE_OPTIONS "-Wa,-I${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(mbot_fw_board PRIVATE mbot_fw_app mbot_usb mbot_protocol mbot_core mbot_fw_codec)

# The BHI160B RAM patch is Bosch's binary and never part of this repository: the user names the
# file (the stock MBot firmware's mbot/include/mbot/imu/firmware/BHI160B_fw.h, a C array, or a
# raw .fw image). Without it the firmware is built with an empty blob and reports a BHI160B as
# "not loaded (no patch in this build)"; an ICM-20948, the motors and odometry are unaffected.
set(MBOT_BHI160B_PATCH "" CACHE FILEPATH
    "Bosch BHI160B RAM patch (BHI160B_fw.h C array or .fw image) to link into the firmware")
# Two more images for the PIL tests, with made-up patches (a valid one and one whose header CRC
# is wrong); never Bosch's file.
option(MBOT_FIRMWARE_TEST_IMAGES "Also build the PIL test images with made-up BHI160B patches" ON)
set(MBOT_BHI160B_TEST_PAYLOAD_BYTES 21504)
set(MBOT_BHI160B_PATCH_TOOL "${MBOT_TOOLS_BIN}/mbot-bhi160b-patch")

# One firmware image: NAME.elf/.bin/.uf2/.size.txt/.map with the patch blob BLOB (a file the
# caller's custom command writes).
function(mbot_firmware_image name blob)
  set(blob_s "${CMAKE_CURRENT_BINARY_DIR}/${name}_bhi160b_patch.S")
  set(BLOB "${blob}")
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/bhi160b_patch_blob.S.in" "${blob_s}" @ONLY)
  set_source_files_properties("${blob_s}" PROPERTIES OBJECT_DEPENDS "${blob}")
  add_executable(${name} $<TARGET_OBJECTS:mbot_fw_board> "${blob_s}")
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
    LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/memmap.ld")
  add_custom_target(${name}_patch_blob DEPENDS "${blob}")
  add_dependencies(${name} ${name}_patch_blob)
  target_link_libraries(${name} PRIVATE mbot_fw_app mbot_usb mbot_protocol mbot_core mbot_fw_codec m)
  target_link_options(${name} PRIVATE
    -T "${CMAKE_CURRENT_SOURCE_DIR}/memmap.ld"
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map
    -Wl,--print-memory-usage)
  # ELF -> BIN -> UF2, and the size report.
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> ${name}.bin
    COMMAND "${MBOT_UF2CONV}" ${name}.bin ${name}.uf2 0x10000000
    COMMAND "${MBOT_UF2CONV}" --check ${name}.uf2
    COMMAND ${CMAKE_COMMAND} -DSIZE_TOOL=${CMAKE_SIZE} -DELF=$<TARGET_FILE:${name}>
            -DNAME=${name} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.size.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/size_report.cmake
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    BYPRODUCTS ${name}.bin ${name}.uf2 ${name}.size.txt
    COMMENT "${name}: BIN, UF2 and size report")
endfunction()

set(patch_blob "${CMAKE_CURRENT_BINARY_DIR}/bhi160b_patch.bin")
if(MBOT_BHI160B_PATCH)
  if(NOT EXISTS "${MBOT_BHI160B_PATCH}")
    message(FATAL_ERROR "MBOT_BHI160B_PATCH: no such file: ${MBOT_BHI160B_PATCH}")
  endif()
  add_custom_command(OUTPUT "${patch_blob}"
    COMMAND "${MBOT_BHI160B_PATCH_TOOL}" convert "${MBOT_BHI160B_PATCH}" "${patch_blob}"
    DEPENDS "${MBOT_BHI160B_PATCH}" mbot_host_tools
    COMMENT "BHI160B patch: ${MBOT_BHI160B_PATCH} -> linked blob")
  message(STATUS "BHI160B patch: ${MBOT_BHI160B_PATCH} (checked and converted at build time)")
else()
  add_custom_command(OUTPUT "${patch_blob}"
    COMMAND "${MBOT_BHI160B_PATCH_TOOL}" none "${patch_blob}"
    DEPENDS mbot_host_tools
    COMMENT "BHI160B patch: none (empty blob)")
  message(STATUS "BHI160B patch: none given (-DMBOT_BHI160B_PATCH=/path/to/BHI160B_fw.h). The "
                 "firmware builds without it and reports a BHI160B as 'not loaded (no patch in "
                 "this build)', LED 6 blinks; motors, odometry and an ICM-20948 are unaffected.")
endif()
mbot_firmware_image(mbot_firmware "${patch_blob}")

if(MBOT_FIRMWARE_TEST_IMAGES)
  foreach(variant good bad_crc)
    set(test_patch "${CMAKE_CURRENT_BINARY_DIR}/bhi160b_test_patch_${variant}.fw")
    set(extra "")
    if(variant STREQUAL "bad_crc")
      set(extra "--bad-crc")
    endif()
    add_custom_command(OUTPUT "${test_patch}"
      COMMAND "${MBOT_BHI160B_PATCH_TOOL}" make-test "${test_patch}"
              ${MBOT_BHI160B_TEST_PAYLOAD_BYTES} 1 ${extra}
      DEPENDS mbot_host_tools
      COMMENT "BHI160B made-up test patch (${variant})")
    mbot_firmware_image(mbot_firmware_bhi160b_${variant} "${test_patch}")
  endforeach()
endif()
