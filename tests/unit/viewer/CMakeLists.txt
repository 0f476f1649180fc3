botlab_add_gtest(viewer_unit_tests
  SOURCES display_check_test.cpp goal_path_test.cpp goal_sender_test.cpp layers_test.cpp renderer_test.cpp scene_feeder_test.cpp
          scene_test.cpp view_transform_test.cpp
  LIBS botlab_viewer botlab_viewer_lcm opencv_imgproc
  LABELS unit viewer)
