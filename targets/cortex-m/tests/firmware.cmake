# The firmware: heap-free ELFs, and the loop against the scripted robot.
foreach(fw rprime_firmware rprime_firmware_qemu rprime_firmware_roaming rprime_firmware_roaming_qemu)
  add_test(NAME cortex_m:${fw}-heap-free COMMAND ${here}/check-heap-free ${CMAKE_NM} $<TARGET_FILE:${fw}>)
  set_tests_properties(cortex_m:${fw}-heap-free PROPERTIES LABELS "cortex_m")
endforeach()

# The table CRC each QEMU image prints after 400 SIPs, read from
# docs/TARGETS.md ("`IMAGE 400` prints `firmware: table crc 0x...`"), so the
# figure the document quotes is the one the test checks.
set(targets_md ${PROJECT_SOURCE_DIR}/docs/TARGETS.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${targets_md})
file(READ ${targets_md} targets_md_text)
foreach(fw rprime_firmware_qemu rprime_firmware_roaming_qemu)
  if(NOT targets_md_text MATCHES "`${fw} 400` prints `firmware: table crc (0x[0-9a-f]+)`")
    message(FATAL_ERROR "docs/TARGETS.md does not say what `${fw} 400` prints (`firmware: table crc 0x...`)")
  endif()
  set(crc_${fw} ${CMAKE_MATCH_1})
endforeach()
add_test(NAME cortex_m:firmware-loop-behaves
  COMMAND ${expect} 0 --output-contains "firmware: loop behaved"
          --output-contains "firmware: table crc ${crc_rprime_firmware_qemu}" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime_firmware_qemu> 400)
add_test(NAME cortex_m:firmware-roaming-loop-behaves
  COMMAND ${expect} 0 --output-contains "firmware: loop behaved"
          --output-contains "firmware: learner roaming"
          --output-contains "firmware: flash slot bytes 3328"
          --output-contains "firmware: table crc ${crc_rprime_firmware_roaming_qemu}" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime_firmware_roaming_qemu> 400)
set_tests_properties(cortex_m:firmware-loop-behaves cortex_m:firmware-roaming-loop-behaves PROPERTIES LABELS "cortex_m")
foreach(learner paper roaming)
  if(learner STREQUAL paper)
    set(name cortex_m:firmware-boots-deployed-table)
    set(fw rprime_firmware_qemu)
  else()
    set(name cortex_m:firmware-roaming-boots-deployed-table)
    set(fw rprime_firmware_roaming_qemu)
  endif()
  add_test(NAME ${name}
    COMMAND ${here}/tests/deploy-roundtrip ${CMAKE_CURRENT_BINARY_DIR}/deploy-${learner}
            ${PROJECT_SOURCE_DIR}/tools/export-table ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:${fw}>)
  set_tests_properties(${name} PROPERTIES LABELS "cortex_m")
endforeach()

# The watchdog (firmware/board.hpp): its NMI sends the stop, then its second
# expiry resets; fed once per tick it never fires, then starved it does; fed
# too slowly (600 ms ticks) it fires while fed. Under
# -icount, so that QEMU's time (both timers) is the instruction count.
foreach(prog watchdog_trip watchdog_fed)
  rprime_cortex_m_program(${prog} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${prog}.cpp LIBS rprime_firmware_board)
endforeach()
add_test(NAME cortex_m:watchdog-nmi-stops-then-resets
  COMMAND ${here}/tests/watchdog-trip ${CMAKE_CURRENT_BINARY_DIR}/watchdog ${expect}
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:watchdog_trip>)
add_test(NAME cortex_m:watchdog-fed-never-fires
  COMMAND ${expect} 0 --output-contains "never fired while fed; fired and reset once starved" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:watchdog_fed> 30 100)
add_test(NAME cortex_m:watchdog-slow-feed-fires
  COMMAND ${expect} 1 --output-contains "FAILED: the watchdog fired while fed" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:watchdog_fed> 3 600)
set_tests_properties(cortex_m:watchdog-fed-never-fires cortex_m:watchdog-slow-feed-fires
  PROPERTIES ENVIRONMENT "RPRIME_QEMU_OPTS=-icount shift=7,align=off;RPRIME_QEMU_TIMEOUT=30")
set_tests_properties(cortex_m:watchdog-nmi-stops-then-resets cortex_m:watchdog-fed-never-fires
  cortex_m:watchdog-slow-feed-fires PROPERTIES LABELS "cortex_m")

# The board's panic and fault hooks: with QEMU's semihosting (a harness)
# they stop the motors and the run reports as before; with no semihosting
# (a board without a debugger) they stop the motors and reset.
rprime_cortex_m_program(panic_reset SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/panic_reset.cpp LIBS rprime_firmware_board)
rprime_cortex_m_program(panic_reset_fault SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/panic_reset.cpp LIBS rprime_firmware_board)
target_compile_definitions(panic_reset_fault PRIVATE PANIC_RESET_FAULT)
add_test(NAME cortex_m:panic-reports-under-semihosting
  COMMAND ${expect} 253 --output-contains "deliberate panic from panic_reset" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:panic_reset>)
add_test(NAME cortex_m:fault-reports-under-semihosting
  COMMAND ${expect} 254 --output-contains "fault: exception" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:panic_reset> fault)
add_test(NAME cortex_m:panic-resets-without-debugger
  COMMAND ${here}/tests/panic-reset ${CMAKE_CURRENT_BINARY_DIR}/panic-reset ${RPRIME_QEMU_MACHINE}
          $<TARGET_FILE:panic_reset>)
add_test(NAME cortex_m:fault-resets-without-debugger
  COMMAND ${here}/tests/panic-reset ${CMAKE_CURRENT_BINARY_DIR}/fault-reset ${RPRIME_QEMU_MACHINE}
          $<TARGET_FILE:panic_reset_fault>)
set_tests_properties(cortex_m:panic-reports-under-semihosting cortex_m:fault-reports-under-semihosting
  cortex_m:panic-resets-without-debugger cortex_m:fault-resets-without-debugger PROPERTIES LABELS "cortex_m")
