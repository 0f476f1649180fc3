# Host tools for the RP2040 firmware image: mbot-boot2-patch (boot2 CRC), mbot-uf2conv (UF2) and
# mbot-bhi160b-patch (the BHI160B RAM patch blob).
# Built by the top-level build (added from mbot_firmware/rp2040/host.cmake, tested in
# tests/unit/firmware/app) and, as a standalone project with the host compiler, by the cross build in
# mbot_firmware/rp2040, which needs them at build time.
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(mbot_firmware_tools LANGUAGES C)
  set(CMAKE_C_STANDARD 11)
  set(CMAKE_C_STANDARD_REQUIRED ON)
  set(CMAKE_C_EXTENSIONS OFF)
  add_compile_options(-Wall -Wextra -Wshadow -Werror)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../app/codec.cmake)

# The formats as a library, so the unit tests check the exact code the tools run.
# bhi160b_protocol.c is the firmware's own patch header check (../app), compiled in here so the
# standalone tools project needs nothing else of the app.
add_library(mbot_image_formats STATIC src/boot2.c src/uf2.c src/bhi160b_image.c
            ${CMAKE_CURRENT_SOURCE_DIR}/../app/src/bhi160b_protocol.c)
target_include_directories(mbot_image_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/../app/include)
target_link_libraries(mbot_image_formats PUBLIC mbot_fw_codec)

add_executable(mbot-boot2-patch src/boot2_patch_main.c src/file_io.c)
target_link_libraries(mbot-boot2-patch PRIVATE mbot_image_formats)
add_executable(mbot-uf2conv src/uf2conv_main.c src/file_io.c)
target_link_libraries(mbot-uf2conv PRIVATE mbot_image_formats)
add_executable(mbot-bhi160b-patch src/bhi160b_patch_main.c src/file_io.c)
target_link_libraries(mbot-bhi160b-patch PRIVATE mbot_image_formats)
