# The Foxglove tests are Python scripts run with the project's .venv/ (scripts/setup.sh); without
# it each case is skipped with a message saying so. They share case_runner.py.
set(venv_python "${PROJECT_SOURCE_DIR}/.venv/bin/python")

# botlab_foxglove_python_tests(NAME SCRIPT CASES case... ENV VAR=VALUE... [PROPERTIES prop value...]):
# one test NAME.CASE per case, running `SCRIPT CASE` from the project root with ENV and
# BOTLAB_SOURCE_DIR set; labels integration and foxglove, exit 77 is a skip.
function(botlab_foxglove_python_tests name script)
  cmake_parse_arguments(arg "" "" "CASES;ENV;PROPERTIES" ${ARGN})
  foreach(case ${arg_CASES})
    add_test(NAME ${name}.${case}
      COMMAND "${CMAKE_COMMAND}" -E env ${arg_ENV} "BOTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
        sh -c "if [ ! -x \"$0\" ]; then echo \"SKIP: $0 missing: run scripts/setup.sh (the Python tools in .venv/)\"; exit 77; fi; exec \"$0\" \"$@\""
        "${venv_python}" "${CMAKE_CURRENT_SOURCE_DIR}/${script}" ${case}
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(${name}.${case} PROPERTIES LABELS "integration;foxglove" SKIP_RETURN_CODE 77 ${arg_PROPERTIES})
  endforeach()
endfunction()

# botlab-log export --mcap read back with the independent `mcap` reader and compared with the LCM
# log message by message (mcap_export_test.py).
botlab_foxglove_python_tests(FoxgloveMcapExport mcap_export_test.py
  CASES simulator real-square current-mbot damaged
  ENV "BOTLAB_LOG=$<TARGET_FILE:botlab-log>"
      "BOTLAB_SIM=$<TARGET_FILE:botlab-sim>"
      "BOTLAB_COMPAT=$<TARGET_FILE:mbot_compat>"
      "BOTLAB_LCM_PYTHON=${PROJECT_BINARY_DIR}/botlab/foxglove/lcm_python")

# botlab-foxglove live: Foxglove's own WebSocket client (@foxglove/ws-protocol, client/, npm ci by
# scripts/setup.sh) watches a simulated exploration played onto LCM through a hub on 127.0.0.1.
botlab_foxglove_python_tests(FoxgloveLiveServer live_server_test.py
  CASES exploration goal bad-input
  ENV "BOTLAB_FOXGLOVE=${PROJECT_BINARY_DIR}/botlab/apps/botlab-foxglove"
      "BOTLAB_EXPLORE=$<TARGET_FILE:botlab>"
  PROPERTIES RESOURCE_LOCK foxglove_live TIMEOUT 300)
