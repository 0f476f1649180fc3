# Planning programs.
add_executable(astar_test astar_test.cpp)
target_link_libraries(astar_test PRIVATE botlab_planning CLI11::CLI11 nlohmann_json::nlohmann_json)

# botlab-map distances: the planner's obstacle distance grid as CSV and PNG.
target_link_libraries(botlab-map PRIVATE botlab_planning opencv_imgproc)
