botlab_add_gtest(common_tests
  SOURCES pose2_test.cpp grid_traversal_test.cpp occupancy_grid_test.cpp map_file_test.cpp statistics_test.cpp random_test.cpp
  LIBS botlab_common
  LABELS "unit;common")
# RobotModel against every part that takes the robot's body (planner, explorer, goal planner,
# viewer, simulator, firmware constants): links those libraries.
botlab_add_gtest(robot_model_test
  SOURCES robot_model_test.cpp
  LIBS botlab_common botlab_planning botlab_explore botlab_goal_planner_node botlab_viewer botlab_sim
  LABELS "unit;common")
