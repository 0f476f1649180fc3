# Test tiers, by ctest label: unit (fast, no data), integration (real logs, simulator runs),
# firmware (the control core and firmware logic on the host), pil (the firmware binary in an
# emulator), benchmark (not run by default: `ctest -L benchmark`).
add_subdirectory(unit/common)
add_subdirectory(unit/messages)
add_subdirectory(unit/evaluation)
add_subdirectory(integration)
foreach(optional_dir unit/firmware unit/sim integration/sim unit/slam integration/slam
                     unit/planning integration/planning unit/control integration/control
                     unit/protocol integration/bridge unit/bridge pil unit/explore integration/explore
                     unit/logtools integration/figures
                     unit/viewer integration/viewer unit/nodes integration/nodes
                     unit/rplidar integration/rplidar unit/robot integration/robot unit/twin integration/twin
                     unit/compat integration/compat unit/foxglove integration/foxglove)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${optional_dir}/CMakeLists.txt")
    add_subdirectory(${optional_dir})
  endif()
endforeach()
