# The viewer program. Libraries in botlab/viewer (botlab_viewer, botlab_viewer_lcm).
add_executable(botgui ${CMAKE_CURRENT_LIST_DIR}/botgui.cpp)
target_link_libraries(botgui PRIVATE botlab_viewer_lcm CLI11::CLI11 opencv_highgui)
