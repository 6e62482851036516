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

set(RPRIME_LOOP_FIRMWARE_ROAMING
  ${PROJECT_SOURCE_DIR}/build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware_roaming
  CACHE FILEPATH "Board firmware ELF of the recommended learner the loop tests run under QEMU")

foreach(scenario learn resume reconnect realtime parity roaming)
  if(scenario STREQUAL roaming)
    set(fw ${RPRIME_LOOP_FIRMWARE_ROAMING})
  else()
    set(fw ${RPRIME_LOOP_FIRMWARE})
  endif()
  add_test(NAME loop:firmware-${scenario}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware-loop ${scenario} $<TARGET_FILE:rprime-sim>
            ${fw} ${CMAKE_CURRENT_BINARY_DIR}/firmware-${scenario} $<TARGET_FILE:rprime>)
  set_tests_properties(loop:firmware-${scenario} PROPERTIES
    LABELS loop SKIP_RETURN_CODE 77 RUN_SERIAL ON TIMEOUT 120)
endforeach()

# rprime-linux of the armhf and aarch64 builds under qemu-user.
set(RPRIME_LOOP_LINUX_AARCH64 ${PROJECT_SOURCE_DIR}/build/aarch64/targets/linux/rprime-linux
  CACHE FILEPATH "aarch64 rprime-linux the loop tests run under qemu-aarch64")
set(RPRIME_LOOP_LINUX_ARMHF ${PROJECT_SOURCE_DIR}/build/armhf/targets/linux/rprime-linux
  CACHE FILEPATH "armhf rprime-linux the loop tests run under qemu-arm")
foreach(arch aarch64 armhf)
  if(arch STREQUAL aarch64)
    set(qemu qemu-aarch64)
    set(sysroot /usr/aarch64-linux-gnu)
    set(prog ${RPRIME_LOOP_LINUX_AARCH64})
  else()
    set(qemu qemu-arm)
    set(sysroot /usr/arm-linux-gnueabihf)
    set(prog ${RPRIME_LOOP_LINUX_ARMHF})
  endif()
  foreach(scenario resume reconnect)
    add_test(NAME loop:linux-${arch}-${scenario}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/linux-loop ${scenario} $<TARGET_FILE:rprime-sim> ${qemu} ${sysroot} ${prog}
              ${CMAKE_CURRENT_BINARY_DIR}/linux-${arch}-${scenario})
    set_tests_properties(loop:linux-${arch}-${scenario} PROPERTIES
      LABELS loop SKIP_RETURN_CODE 77 RUN_SERIAL ON TIMEOUT 120)
  endforeach()
endforeach()
