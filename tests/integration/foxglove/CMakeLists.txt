# botlab-log export --mcap read back with the independent `mcap` reader and compared with the LCM
# log message by message (mcap_export_test.py). Runs with the project's .venv/ (scripts/setup.sh);
# without it each case is skipped with a message saying so.
set(venv_python "${PROJECT_SOURCE_DIR}/.venv/bin/python")
foreach(case simulator real-square current-mbot damaged)
  add_test(NAME FoxgloveMcapExport.${case}
    COMMAND "${CMAKE_COMMAND}" -E env
      "BOTLAB_LOG=$<TARGET_FILE:botlab-log>"
      "BOTLAB_SIM=$<TARGET_FILE:botlab-sim>"
      "BOTLAB_COMPAT=$<TARGET_FILE:mbot_compat>"
      "BOTLAB_LCM_PYTHON=${PROJECT_BINARY_DIR}/botlab/foxglove/lcm_python"
      "BOTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      sh -c "if [ ! -x \"$0\" ]; then echo \"SKIP: $0 missing: run scripts/setup.sh (the Python tools in .venv/)\"; exit 77; fi; exec \"$0\" \"$@\""
      "${venv_python}" "${CMAKE_CURRENT_SOURCE_DIR}/mcap_export_test.py" ${case}
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(FoxgloveMcapExport.${case} PROPERTIES LABELS "integration;foxglove" SKIP_RETURN_CODE 77)
endforeach()

# botlab-foxglove live: Foxglove's own WebSocket client (@foxglove/ws-protocol, client/, npm ci by
# scripts/setup.sh) watches a simulated exploration played onto LCM through a hub on 127.0.0.1.
foreach(case exploration goal bad-input)
  add_test(NAME FoxgloveLiveServer.${case}
    COMMAND "${CMAKE_COMMAND}" -E env
      "BOTLAB_FOXGLOVE=${PROJECT_BINARY_DIR}/botlab/apps/botlab-foxglove"
      "BOTLAB_EXPLORE=$<TARGET_FILE:botlab>"
      "BOTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      sh -c "if [ ! -x \"$0\" ]; then echo \"SKIP: $0 missing: run scripts/setup.sh (the Python tools in .venv/)\"; exit 77; fi; exec \"$0\" \"$@\""
      "${venv_python}" "${CMAKE_CURRENT_SOURCE_DIR}/live_server_test.py" ${case}
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(FoxgloveLiveServer.${case} PROPERTIES LABELS "integration;foxglove" SKIP_RETURN_CODE 77
                       RESOURCE_LOCK foxglove_live TIMEOUT 300)
endforeach()
