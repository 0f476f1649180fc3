botlab_add_gtest(common_tests
  SOURCES pose2_test.cpp grid_traversal_test.cpp occupancy_grid_test.cpp map_file_test.cpp statistics_test.cpp random_test.cpp
  LIBS botlab_common
  LABELS "unit;common")
