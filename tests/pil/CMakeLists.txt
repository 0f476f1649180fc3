# Firmware tests: the PIL plant and helpers with their unit tests (plant/), and
# processor-in-the-loop tests that run the built UF2 in the rp2040js emulator coupled to the
# simulator's models (harness/, label pil). See README.md. The host unit tests of the firmware
# application and image tools are with the other unit tests, in tests/unit/firmware/app.
if(TARGET botlab_sim)
  add_subdirectory(plant)
endif()

get_property(mbot_firmware_uf2 GLOBAL PROPERTY MBOT_FIRMWARE_UF2)
get_property(mbot_firmware_dir GLOBAL PROPERTY MBOT_FIRMWARE_BHI160B_DIR)
find_program(MBOT_NODE node)
set(pil_harness "${CMAKE_CURRENT_SOURCE_DIR}/harness")

# Without node nothing here can run; without the firmware image or the simulator only the
# emulator's quirk checks can. Either way ctest shows the reason as a skipped test. (A missing
# `npm ci` is found when the tests run: run.mjs skips them, exit 77.)
set(pil_missing "")
if(NOT MBOT_NODE)
  set(pil_missing "node not found (Debian: apt-get install nodejs npm; scripts/setup.sh)")
elseif(NOT mbot_firmware_uf2)
  set(pil_missing "no firmware image: arm-none-eabi-gcc not found (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi)")
elseif(NOT TARGET mbot-pil-plant OR NOT TARGET mbot_bridge)
  set(pil_missing "the simulator (sim/) or mbot_bridge is not part of this build")
endif()

function(pil_test name scenario)
  add_test(NAME pil_${name} COMMAND ${MBOT_NODE} ${pil_harness}/run.mjs ${scenario} ${ARGN}
           WORKING_DIRECTORY ${pil_harness})
  set_tests_properties(pil_${name} PROPERTIES LABELS pil SKIP_RETURN_CODE 77 TIMEOUT 120)
endfunction()

if(MBOT_NODE)
  pil_test(quirks quirks)
endif()
if(pil_missing)
  message(STATUS "PIL scenarios: skipped (${pil_missing})")
  add_test(NAME pil_scenarios COMMAND sh -c "echo 'SKIP: PIL scenarios: ${pil_missing}'; exit 77")
  set_tests_properties(pil_scenarios PROPERTIES LABELS pil SKIP_RETURN_CODE 77)
  return()
endif()

set(uf2 --uf2 ${mbot_firmware_uf2})
set(plant --plant $<TARGET_FILE:mbot-pil-plant>)
set(sil --sil $<TARGET_FILE:mbot-pil-sil-drive>)
pil_test(boot boot ${uf2})
pil_test(boot_uart boot ${uf2} --link uart)  # the second host link, UART0
pil_test(usb usb ${uf2})
pil_test(calib_store calib_store ${uf2})
pil_test(velocity_step velocity_step ${uf2} ${plant})
pil_test(odometry_ideal odometry ${uf2} ${plant} ${sil} --noise ideal)
pil_test(odometry_realistic odometry ${uf2} ${plant} ${sil} --noise realistic)
pil_test(link_errors link_errors ${uf2} ${plant})
pil_test(watchdog watchdog ${uf2} ${plant})
pil_test(calibration calibration ${uf2} ${plant} ${sil})
pil_test(determinism determinism ${uf2} ${plant})
pil_test(full_stack full_stack ${uf2} ${plant} --pty $<TARGET_FILE:mbot-pil-pty>
         --bridge $<TARGET_FILE:mbot_bridge> --drive-host $<TARGET_FILE:mbot-pil-drive-host>)
# The BHI160B images and their made-up patches (mbot_firmware/rp2040/CMakeLists.txt).
foreach(variant good bad_crc)
  set(bhi_${variant} --uf2 ${mbot_firmware_dir}/mbot_firmware_bhi160b_${variant}.uf2
      --patch ${mbot_firmware_dir}/bhi160b_test_patch_${variant}.fw)
endforeach()
pil_test(bhi160b bhi160b ${bhi_good} ${plant})
pil_test(bhi160b_bad_crc bhi160b_bad_crc ${bhi_bad_crc} ${plant})
pil_test(bhi160b_no_patch bhi160b_no_patch ${uf2} --patch ${mbot_firmware_dir}/bhi160b_test_patch_good.fw)
# The same with one busy loop per CPU beside it (scenarios/full_stack_stress.mjs): 20-30 s on the
# project's 2-core machine (8-13 s without the hogs), so it stays in the normal suite; alone
# (RUN_SERIAL) so that its hogs slow no other test. `-LE stress` leaves it out.
pil_test(full_stack_stress full_stack_stress ${uf2} ${plant} --pty $<TARGET_FILE:mbot-pil-pty>
         --bridge $<TARGET_FILE:mbot_bridge> --drive-host $<TARGET_FILE:mbot-pil-drive-host>)
set_tests_properties(pil_full_stack_stress PROPERTIES LABELS "pil;stress" RUN_SERIAL TRUE)
