# Foxglove: BotLab logs as MCAP with Foxglove's schemas (export_mcap.py, Foxglove's own SDK in
# the project's .venv/), launched from botlab-log after the project's log reader has read the log.
set(lcm_python_dir "${CMAKE_CURRENT_BINARY_DIR}/lcm_python")
file(GLOB botlab_lcm_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm")
file(GLOB mbot_lcm_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/lcmtypes/mbot_lcm_msgs/*.lcm")
add_custom_command(
  OUTPUT "${lcm_python_dir}/lcmtypes/__init__.py" "${lcm_python_dir}/mbot_lcm_msgs/__init__.py"
  COMMAND "${CMAKE_COMMAND}" -E rm -rf "${lcm_python_dir}"
  COMMAND "${LCM_GEN}" --python --ppath "${lcm_python_dir}" ${botlab_lcm_files} ${mbot_lcm_files}
  DEPENDS ${botlab_lcm_files} ${mbot_lcm_files}
  COMMENT "lcm-gen --python (the exporter's bindings)"
  VERBATIM)
add_custom_target(botlab_lcm_python DEPENDS "${lcm_python_dir}/lcmtypes/__init__.py")

add_library(botlab_foxglove_export STATIC mcap_export.cpp)
target_link_libraries(botlab_foxglove_export PUBLIC botlab_messages)
target_compile_definitions(botlab_foxglove_export PRIVATE
  BOTLAB_VENV_PYTHON="${PROJECT_SOURCE_DIR}/.venv/bin/python"
  BOTLAB_FOXGLOVE_EXPORTER="${CMAKE_CURRENT_SOURCE_DIR}/export_mcap.py"
  BOTLAB_LCM_PYTHON_DIR="${lcm_python_dir}")
add_dependencies(botlab_foxglove_export botlab_lcm_python)
