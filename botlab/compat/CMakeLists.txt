# Translation between BotLab's 2017 messages and the current MBot's (mbot_lcm_msgs), as plain
# structs: unit conversions, the channel table, the echo filter. No LCM here (the mbot_compat
# node in botlab/nodes is the LCM edge).
add_library(botlab_compat STATIC
  channel_map.cpp
  echo_filter.cpp
  translation.cpp)
target_link_libraries(botlab_compat PUBLIC botlab_common)
