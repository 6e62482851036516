# The cross-compiled programs in the loop (label `loop`): the board
# firmware under QEMU (targets/cortex-m/run-board) and rprime-linux under
# qemu-user, each driving this build's rprime-sim. They use the cross
# builds' binaries (RPRIME_LOOP_*: the presets' build trees by default) and
# exit 77 (skipped) where those are not built, except with
# RPRIME_LOOP_REQUIRED=1 (CI stage 35-loop), where that fails.
# Real-time runs: RUN_SERIAL, so a parallel ctest does not starve them.
if(CMAKE_CROSSCOMPILING OR NOT TARGET rprime-sim OR NOT TARGET rprime)
  return()
endif()
set(RPRIME_LOOP_FIRMWARE ${PROJECT_SOURCE_DIR}/build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware
  CACHE FILEPATH "Board firmware ELF the loop tests run under QEMU")

foreach(scenario learn resume reconnect realtime parity)
  add_test(NAME loop:firmware-${scenario}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware-loop ${scenario} $<TARGET_FILE:rprime-sim>
            ${RPRIME_LOOP_FIRMWARE} ${CMAKE_CURRENT_BINARY_DIR}/firmware-${scenario} $<TARGET_FILE:rprime>)
  set_tests_properties(loop:firmware-${scenario} PROPERTIES
    LABELS loop SKIP_RETURN_CODE 77 RUN_SERIAL ON TIMEOUT 120)
endforeach()
