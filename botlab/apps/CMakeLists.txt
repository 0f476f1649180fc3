# Command-line programs, each a thin layer over the libraries. Programs of one concern are
# declared in that concern's fragment here (slam.cmake, planning.cmake, ...).
# Each fragment is listed: a missing one stops the configure step.
add_executable(botlab-log botlab_log.cpp)
target_link_libraries(botlab-log PRIVATE botlab_logtools CLI11::CLI11)

add_executable(botlab-map botlab_map.cpp)
target_link_libraries(botlab-map PRIVATE botlab_common CLI11::CLI11 nlohmann_json::nlohmann_json)

include("${CMAKE_CURRENT_SOURCE_DIR}/bridge.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/compat.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/control.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/explore.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/foxglove.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/planning.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/robot.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/rplidar.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/slam.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/viewer.cmake")
