# `botlab twin` end to end: the robot's programs over the emulated serial links (firmware UF2 in
# rp2040js, emulated RPLidar) drive a square in a room and map it. About a minute of wall time
# with the emulator paced to it, so alone (RUN_SERIAL); skipped, saying why, without node,
# rp2040js or the firmware image (the twin exits 77, the test reports GTEST_SKIP).
add_executable(twin_room_square_test twin_room_square_test.cpp)
target_link_libraries(twin_room_square_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(twin_room_square_test PRIVATE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(twin_room_square_test PRIVATE BOTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BOTLAB_EXE="$<TARGET_FILE:botlab>")
add_dependencies(twin_room_square_test botlab mbot_bridge rplidar_driver slam motion_controller drive_square)
if(TARGET mbot-pil-plant)
  add_dependencies(twin_room_square_test mbot-pil-plant mbot-pil-pty)
endif()
add_test(NAME twin_room_square COMMAND twin_room_square_test WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(twin_room_square PROPERTIES LABELS "integration;twin" RUN_SERIAL TRUE TIMEOUT 300
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
