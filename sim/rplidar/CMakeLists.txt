# The emulated RPLidar: the device end of the protocol (botlab/drivers/rplidar) with the
# simulator's lidar model, on a pseudo-terminal, with faults. See README.md.
add_library(botlab_rplidar_emulator STATIC
  emulated_rplidar.cpp
  emulator_runner.cpp
  pose_track.cpp
  pseudo_terminal.cpp)
target_link_libraries(botlab_rplidar_emulator PUBLIC botlab_sim botlab_rplidar_protocol PRIVATE util)

add_executable(rplidar_emulator rplidar_emulator_main.cpp)
target_link_libraries(rplidar_emulator PRIVATE botlab_rplidar_emulator botlab_messages CLI11::CLI11)
