# The firmware: heap-free ELFs, and the loop against the scripted robot.
foreach(fw rprime_firmware rprime_firmware_qemu)
  add_test(NAME cortex_m:${fw}-heap-free COMMAND ${here}/check-heap-free ${CMAKE_NM} $<TARGET_FILE:${fw}>)
  set_tests_properties(cortex_m:${fw}-heap-free PROPERTIES LABELS "cortex_m")
endforeach()
add_test(NAME cortex_m:firmware-loop-behaves
  COMMAND ${expect} 0 --output-contains "firmware: loop behaved" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime_firmware_qemu> 400)
set_tests_properties(cortex_m:firmware-loop-behaves PROPERTIES LABELS "cortex_m")
add_test(NAME cortex_m:firmware-boots-deployed-table
  COMMAND ${here}/tests/deploy-roundtrip ${CMAKE_CURRENT_BINARY_DIR}/deploy
          ${PROJECT_SOURCE_DIR}/tools/export-table ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime_firmware_qemu>)
set_tests_properties(cortex_m:firmware-boots-deployed-table PROPERTIES LABELS "cortex_m")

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
