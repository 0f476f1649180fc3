# `botlab robot` (bring the robot's programs up and supervise them) and `botlab twin` (the same
# against the emulated board and lidar): subcommands of the `botlab` umbrella (explore.cmake).
# The twin finds the PIL harness in the source tree (BOTLAB_SOURCE_DIR; --harness overrides).
add_library(botlab_robot_session STATIC ${CMAKE_CURRENT_LIST_DIR}/robot/robot_session.cpp)
target_link_libraries(botlab_robot_session PUBLIC botlab_robot botlab_messages)
target_sources(botlab PRIVATE ${CMAKE_CURRENT_LIST_DIR}/robot/botlab_robot.cpp ${CMAKE_CURRENT_LIST_DIR}/robot/botlab_twin.cpp)
target_link_libraries(botlab PRIVATE botlab_robot_session botlab_twin botlab_rplidar_emulator nlohmann_json::nlohmann_json)
target_compile_definitions(botlab PRIVATE BOTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
