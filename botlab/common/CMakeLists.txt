# Domain types and BotLab file formats. No LCM here.
add_library(botlab_common STATIC
  grid_image.cpp
  grid_traversal.cpp
  input_error.cpp
  map_file.cpp
  occupancy_grid.cpp
  pose2.cpp
  random.cpp
  statistics.cpp
  text_scan.cpp)
target_include_directories(botlab_common PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(botlab_common PUBLIC opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
