# Tests of the Cortex-M runtime and programs (bare-metal builds; added from
# toolchain/tests after enable_testing()).
set(here ${PROJECT_SOURCE_DIR}/targets/cortex-m)
set(expect ${PROJECT_SOURCE_DIR}/toolchain/expect-status)
set(soft_float "")
if(NOT CMAKE_CXX_FLAGS MATCHES "mfloat-abi=hard")
  set(soft_float --no-float)
endif()

# core/ is heap-, exception- and (soft-float CPUs) float-free.
add_test(NAME cortex_m:core-symbols
  COMMAND ${PROJECT_SOURCE_DIR}/tools/check-core-symbols ${CMAKE_NM} $<TARGET_FILE:rprime_core> ${soft_float})

# The probe ELF is heap-free; the check itself catches a heap user (a
# Catch2 ELF), and a heap user does not even link as a heap-free program.
add_test(NAME cortex_m:step-probe-heap-free
  COMMAND ${here}/check-heap-free ${CMAKE_NM} $<TARGET_FILE:step_probe>)
add_test(NAME cortex_m:heap-check-catches-malloc
  COMMAND ${expect} 1 --output-contains "malloc" -- ${here}/check-heap-free ${CMAKE_NM} $<TARGET_FILE:trap_catch_test>)
rprime_cortex_m_program(heap_user SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/heap_user.cpp)
set_target_properties(heap_user PROPERTIES EXCLUDE_FROM_ALL ON)
add_test(NAME cortex_m:heap-use-fails-to-link
  COMMAND ${expect} nonzero --output-contains "_sbrk" -- ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target heap_user)
set_tests_properties(cortex_m:heap-use-fails-to-link PROPERTIES RUN_SERIAL ON)  # runs the build tool

# Instructions per controller step under QEMU -icount (see insn_counter.hpp).
add_test(NAME cortex_m:step-probe
  COMMAND ${expect} 0 --output-contains "learn_step instructions" -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:step_probe>)
set_tests_properties(cortex_m:step-probe PROPERTIES ENVIRONMENT "RPRIME_QEMU_OPTS=-icount shift=7,align=off")

set_tests_properties(cortex_m:core-symbols cortex_m:step-probe-heap-free cortex_m:heap-check-catches-malloc
  cortex_m:heap-use-fails-to-link cortex_m:step-probe PROPERTIES LABELS "cortex_m")

# The Cortex-M0 step budget: instructions per learn_step (full record and
# telemetry::counters), the linked core's text and the table CRC, each
# checked against its recorded value (docs/PERFORMANCE.md, "Budgets": the
# instruction budgets are the measured baseline + 5%).
if(RPRIME_CPU_FLAGS MATCHES "cortex-m0")
  add_test(NAME cortex_m:step-budget
    COMMAND ${RPRIME_PYTHON3} ${here}/tests/check-step-budget
      --size-report ${CMAKE_BINARY_DIR}/targets/cortex-m/probe/step_probe.size.txt --core-text 6600
      --mean 566 --max 736 --counters-mean 524 --counters-max 692 --crc 0x41023700
      -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:step_probe>)
  set_tests_properties(cortex_m:step-budget PROPERTIES LABELS "cortex_m"
    ENVIRONMENT "RPRIME_QEMU_OPTS=-icount shift=7,align=off")
  # The check must be able to fail: the same run against budgets below it.
  add_test(NAME cortex_m:step-budget-catches-overrun
    COMMAND ${expect} 1 --output-contains "OVER BUDGET" -- ${RPRIME_PYTHON3} ${here}/tests/check-step-budget
      --size-report ${CMAKE_BINARY_DIR}/targets/cortex-m/probe/step_probe.size.txt --core-text 6600
      --mean 100 --max 736 --counters-mean 524 --counters-max 692 --crc 0x41023700
      -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:step_probe>)
  set_tests_properties(cortex_m:step-budget-catches-overrun PROPERTIES LABELS "cortex_m"
    ENVIRONMENT "RPRIME_QEMU_OPTS=-icount shift=7,align=off")
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/firmware.cmake)
endif()
