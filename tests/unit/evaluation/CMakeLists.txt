botlab_add_gtest(evaluation_unit_tests
  SOURCES
    map_agreement_test.cpp
    trajectory_comparison_test.cpp
    trajectory_metrics_test.cpp
    truth_map_test.cpp
    truth_timing_test.cpp
  LIBS botlab_evaluation
  LABELS "unit;evaluation")
