# Motion control programs.
add_executable(motion_controller motion_controller.cpp)
target_link_libraries(motion_controller PRIVATE botlab_motion_nodes CLI11::CLI11)

add_executable(drive_square drive_square.cpp)
target_link_libraries(drive_square PRIVATE botlab_messages CLI11::CLI11)
