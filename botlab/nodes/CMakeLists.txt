# The node layer (node.hpp): one interface, and the three ways to run a node: live on LCM
# (lcm_node_adapter), several on simulated time (message_bus), offline on a log (log_runner).
add_library(botlab_node_layer STATIC
  lcm_node_adapter.cpp
  log_runner.cpp
  message_bus.cpp)
target_link_libraries(botlab_node_layer PUBLIC botlab_messages)

# The nodes: messages in, a library call, messages out.
add_library(botlab_slam_node STATIC
  lidar_conversion.cpp
  slam_node.cpp)
target_link_libraries(botlab_slam_node PUBLIC botlab_slam botlab_node_layer)

add_library(botlab_exploration_node STATIC exploration_node.cpp)
target_link_libraries(botlab_exploration_node PUBLIC botlab_explore botlab_node_layer)

add_library(botlab_motion_nodes STATIC
  motion_controller_node.cpp
  path_follower_node.cpp)
target_link_libraries(botlab_motion_nodes PUBLIC botlab_control botlab_node_layer)

# mbot_compat's node: the current MBot's messages <-> BotLab's (botlab/compat).
add_library(botlab_compat_node STATIC mbot_compat_node.cpp)
target_link_libraries(botlab_compat_node PUBLIC botlab_compat botlab_node_layer)

# goal_planner's node: a goal pose -> A* path on CONTROLLER_PATH (botgui's click, for botlab-foxglove).
add_library(botlab_goal_planner_node STATIC goal_planner_node.cpp)
target_link_libraries(botlab_goal_planner_node PUBLIC botlab_viewer botlab_planning botlab_node_layer)
