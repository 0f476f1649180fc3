# Included by mbot_firmware/CMakeLists.txt in the host (not cross) build.
#  - Always: the portable firmware logic (../app, target mbot_fw_app) and the image tools
#    (../tools: mbot-boot2-patch, mbot-uf2conv), which the host tests in tests/unit/firmware/app check.
#  - With arm-none-eabi-gcc installed: the firmware itself, as an ExternalProject running this
#    directory's cross build, so a normal build writes
#      <build>/mbot_firmware/rp2040/mbot_firmware.{elf,bin,uf2,size.txt}
#    Its path is published as the global property MBOT_FIRMWARE_UF2 for the PIL tests.
#  - Without it: a STATUS message, and the firmware and its PIL tests are skipped.
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../app ${CMAKE_BINARY_DIR}/mbot_firmware/app)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../tools ${CMAKE_BINARY_DIR}/mbot_firmware/tools)

# The user's Bosch BHI160B RAM patch, handed to the firmware build (rp2040/CMakeLists.txt).
set(MBOT_BHI160B_PATCH "" CACHE FILEPATH
    "Bosch BHI160B RAM patch (BHI160B_fw.h C array or .fw image) to link into the firmware")
find_program(MBOT_ARM_GCC arm-none-eabi-gcc)
find_program(MBOT_ARM_OBJCOPY arm-none-eabi-objcopy)
if(MBOT_ARM_GCC AND MBOT_ARM_OBJCOPY)
  include(ExternalProject)
  set(mbot_fw_bin_dir "${CMAKE_BINARY_DIR}/mbot_firmware/rp2040")
  ExternalProject_Add(mbot_firmware_rp2040
    SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}"
    BINARY_DIR "${mbot_fw_bin_dir}"
    CMAKE_ARGS
      -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_LIST_DIR}/cmake/arm-none-eabi.cmake
      -DCMAKE_BUILD_TYPE=MinSizeRel
      -DMBOT_BHI160B_PATCH=${MBOT_BHI160B_PATCH}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS "${mbot_fw_bin_dir}/mbot_firmware.uf2"
                     "${mbot_fw_bin_dir}/mbot_firmware_bhi160b_good.uf2"
                     "${mbot_fw_bin_dir}/mbot_firmware_bhi160b_bad_crc.uf2")
  set_property(GLOBAL PROPERTY MBOT_FIRMWARE_UF2 "${mbot_fw_bin_dir}/mbot_firmware.uf2")
  # The PIL test images with made-up BHI160B patches, and those patches (rp2040/CMakeLists.txt).
  set_property(GLOBAL PROPERTY MBOT_FIRMWARE_BHI160B_DIR "${mbot_fw_bin_dir}")
  if(MBOT_BHI160B_PATCH)
    message(STATUS "RP2040 firmware: BHI160B patch ${MBOT_BHI160B_PATCH}")
  else()
    message(STATUS "RP2040 firmware: no BHI160B patch given (-DMBOT_BHI160B_PATCH=/path/to/"
                   "BHI160B_fw.h): a BHI160B will be reported 'not loaded'")
  endif()
  message(STATUS "RP2040 firmware: building with ${MBOT_ARM_GCC} -> ${mbot_fw_bin_dir}/mbot_firmware.uf2")
else()
  message(STATUS "RP2040 firmware: arm-none-eabi-gcc not found, skipping the firmware image and "
                 "its PIL tests (Debian: apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)")
endif()
