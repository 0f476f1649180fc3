# botlab-log export --mcap (botlab/foxglove).
target_link_libraries(botlab-log PRIVATE botlab_foxglove_export)
