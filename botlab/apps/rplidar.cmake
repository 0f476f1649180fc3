# The RPLidar driver program (libraries in botlab/drivers/rplidar).
add_executable(rplidar_driver rplidar_driver.cpp)
target_link_libraries(rplidar_driver PRIVATE botlab_rplidar_node CLI11::CLI11)
