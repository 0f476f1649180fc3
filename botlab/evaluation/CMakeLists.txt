# Evaluation: trajectory errors against a truth on one clock (the four clocks, the truth's
# timing and tracked point, alignments), relative pose error and absolute trajectory error, map
# agreement and registration, the map drawn from the truth's poses. Plain C++ on domain types;
# no LCM, no command line (botlab-log rms and slam --report read the logs and print).
add_library(botlab_evaluation STATIC
  map_agreement.cpp
  pose_clocks.cpp
  trajectory_comparison.cpp
  trajectory_metrics.cpp
  truth_map.cpp
  truth_timing.cpp)
# The truth map (truth_map.hpp) is drawn with SLAM's own scan filter and occupancy mapper.
target_link_libraries(botlab_evaluation PUBLIC botlab_common botlab_slam)
