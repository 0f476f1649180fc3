# The current MBot's messages <-> BotLab's (botlab/compat, botlab/nodes/mbot_compat_node).
add_executable(mbot_compat mbot_compat.cpp)
target_link_libraries(mbot_compat PRIVATE botlab_compat_node CLI11::CLI11)
