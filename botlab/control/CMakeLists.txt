# Motion control (no LCM): the rotate-translate-rotate waypoint controller, odometry moved into
# the map frame.
add_library(botlab_control STATIC
  map_frame.cpp
  rtr_controller.cpp
  scan_guard.cpp
  velocity_limiter.cpp)
target_link_libraries(botlab_control PUBLIC botlab_common)
