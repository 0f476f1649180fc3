# scripts/figures/make_figures.sh end to end (--quick), on this build's programs.
botlab_add_gtest(figures_smoke_test
  SOURCES figures_smoke_test.cpp
  LIBS opencv_core opencv_imgcodecs
  LABELS "integration;figures")
target_compile_definitions(figures_smoke_test PRIVATE BOTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(figures_smoke_test botlab-sim botlab-sim-experiment botlab-log botlab-map slam botlab)
