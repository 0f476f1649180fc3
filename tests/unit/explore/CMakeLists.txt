botlab_add_gtest(explore_unit_tests
  SOURCES explorer_test.cpp exploration_node_test.cpp frontier_targets_test.cpp frontier_tour_test.cpp frontiers_test.cpp map_updates_test.cpp
          support_test.cpp
  LIBS botlab_explore botlab_exploration_node botlab_motion_nodes botlab_explore_runner
  LABELS unit explore)
