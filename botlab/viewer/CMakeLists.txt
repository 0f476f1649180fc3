# The viewer behind botgui (see README.md). botlab_viewer: the scene in domain types, the view
# transform, the renderer, map-derived layers, click-to-goal planning; no LCM. botlab_viewer_lcm:
# the edge: messages -> scene, log playback, headless PNG / video rendering.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio highgui)

add_library(botlab_viewer STATIC
  display_check.cpp
  goal_path.cpp
  layers.cpp
  map_layers.cpp
  renderer.cpp
  scene.cpp
  view_transform.cpp)
target_link_libraries(botlab_viewer PUBLIC botlab_explore botlab_slam opencv_core PRIVATE opencv_imgproc)

add_library(botlab_viewer_lcm STATIC
  lcm/annotate.cpp
  lcm/goal_sender.cpp
  lcm/headless.cpp
  lcm/log_playback.cpp
  lcm/scene_feeder.cpp)
target_link_libraries(botlab_viewer_lcm
  PUBLIC botlab_viewer botlab_messages botlab_node_layer
  PRIVATE botlab_slam_node opencv_videoio)

if(BOTLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(viewer_benchmark bench/render_benchmark.cpp)
  target_link_libraries(viewer_benchmark PRIVATE botlab_viewer benchmark::benchmark)
endif()
