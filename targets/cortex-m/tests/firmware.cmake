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
