# mbot-bhi160b-patch end to end, as the firmware build runs it on a user's file:
#   cmake -DTOOL=path/to/mbot-bhi160b-patch -DWORK=scratch_dir -P bhi160b_patch_tool_test.cmake
# A made-up image is written as a Bosch-style C array (BHI160B_fw.h form); converting the .h and
# the raw image must both give the image byte for byte; a damaged .h, a bad magic and a payload
# that is not whole words must be refused with the reason (and the line, for the .h).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run expect_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}${err}")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_output pattern)
  if(NOT run_output MATCHES "${pattern}")
    message(FATAL_ERROR "output does not match '${pattern}':\n${run_output}")
  endif()
endfunction()

run(0 "${TOOL}" make-test "${WORK}/made_up.fw" 1024 3)
file(READ "${WORK}/made_up.fw" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1, " body "${hex}")
file(WRITE "${WORK}/BHI160B_fw.h"
     "/* made-up, Bosch's layout */\n#include <stdint.h>\n\n"
     "const uint8_t bhy1_fw[] = {  // 1040 bytes\n  ${body}\n};\n")

run(0 "${TOOL}" convert "${WORK}/BHI160B_fw.h" "${WORK}/from_h.bin")
expect_output("C array\\): 1040 bytes, payload 1024, header CRC 0x[0-9a-f]+, ROM DI03")
run(0 "${TOOL}" convert "${WORK}/made_up.fw" "${WORK}/from_fw.bin")
expect_output("raw image\\): 1040 bytes")
foreach(out from_h from_fw)
  file(READ "${WORK}/${out}.bin" got HEX)
  if(NOT got STREQUAL hex)
    message(FATAL_ERROR "${out}.bin differs from the image")
  endif()
endforeach()

file(READ "${WORK}/BHI160B_fw.h" text)
string(REPLACE "0x2a, 0x65," "0x2a, 0x65,\n  0x1ff," damaged "${text}")
file(WRITE "${WORK}/damaged.h" "${damaged}")
run(1 "${TOOL}" convert "${WORK}/damaged.h" "${WORK}/x.bin")
expect_output("damaged.h: not a BHI160B patch image nor a C array of one: line 6: value above 255")

string(REPLACE "0x2a, 0x65," "0x2b, 0x65," wrong_magic "${text}")
file(WRITE "${WORK}/wrong_magic.h" "${wrong_magic}")
run(1 "${TOOL}" convert "${WORK}/wrong_magic.h" "${WORK}/x.bin")
expect_output("BHI160B patch refused: bad magic")

string(REPLACE "0x2a, 0x65," "0x2a, 0x65, 0x00," odd "${text}")
file(WRITE "${WORK}/odd.h" "${odd}")
run(1 "${TOOL}" convert "${WORK}/odd.h" "${WORK}/x.bin")
expect_output("payload not a multiple of 4 bytes")

run(2 "${TOOL}" make-test "${WORK}/x.fw" 1023 3)
message(STATUS "mbot-bhi160b-patch: C array and raw image convert identically; bad inputs refused")
