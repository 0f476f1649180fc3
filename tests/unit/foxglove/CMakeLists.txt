# goal_planner's node (botlab-foxglove's goals): planning and its refusals.
botlab_add_gtest(goal_planner_unit_tests
  SOURCES goal_planner_node_test.cpp
  LIBS botlab_goal_planner_node
  LABELS "unit;foxglove")
