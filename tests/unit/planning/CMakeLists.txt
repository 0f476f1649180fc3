botlab_add_gtest(planning_unit_tests
  SOURCES astar_planner_test.cpp clearance_test.cpp distance_grid_test.cpp distance_grid_update_test.cpp grid_segment_test.cpp
          path_simplify_test.cpp poses_file_test.cpp sample_stats_test.cpp
  LIBS botlab_planning opencv_imgproc
  LABELS unit planning)

# Active disambiguation's viewpoint choice (global localization, issue 17).
botlab_add_gtest(disambiguation_unit_tests
  SOURCES disambiguation_viewpoint_test.cpp
  LIBS botlab_planning
  LABELS unit planning slam)
