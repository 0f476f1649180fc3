# mbot_bridge's device discovery on fake /dev and /sys trees.
botlab_add_gtest(bridge_device_discovery_test SOURCES device_discovery_test.cpp
                 LIBS botlab_bridge LABELS "unit;bridge")
