# No false passes: each program here ends in one specific way (pass, status,
# fault, hang, panic, failed Catch2 check) and a ctest checks, through
# toolchain/expect-status, that the emulator wrapper reports exactly that.
# Cross builds only (added from tests/CMakeLists.txt).
set(expect ${PROJECT_SOURCE_DIR}/toolchain/expect-status)
set(emulator ${CMAKE_CROSSCOMPILING_EMULATOR})

function(rprime_trap name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE rprime_warnings rprime::core ${ARGN})
  if(RPRIME_BARE_METAL)
    target_link_libraries(${name} PRIVATE rprime_cortex_m_test_env)
  endif()
endfunction()

function(rprime_trap_test test_name)
  cmake_parse_arguments(T "" "WANT;CONTAINS;TIMEOUT" "COMMAND" ${ARGN})
  set(contains "")
  if(T_CONTAINS)
    set(contains --output-contains "${T_CONTAINS}")
  endif()
  add_test(NAME toolchain:${test_name}
    COMMAND ${expect} ${T_WANT} ${contains} -- ${emulator} ${T_COMMAND})
  set_tests_properties(toolchain:${test_name} PROPERTIES LABELS "toolchain")
  if(T_TIMEOUT)
    set_tests_properties(toolchain:${test_name} PROPERTIES ENVIRONMENT "RPRIME_QEMU_TIMEOUT=${T_TIMEOUT}")
  endif()
endfunction()

foreach(t trap_args trap_status trap_fault trap_hang)
  rprime_trap(${t})
endforeach()
add_executable(trap_catch_test trap_catch_test.cpp)
target_link_libraries(trap_catch_test PRIVATE rprime_catch_main ${RPRIME_CATCH2_TARGET} rprime_warnings)
if(RPRIME_BARE_METAL)
  target_link_libraries(trap_catch_test PRIVATE rprime_cortex_m_test_env)
  rprime_cortex_m_program(trap_panic SOURCES trap_panic.cpp)  # the firmware's panic
  rprime_cortex_m_program(trap_fault_hook SOURCES trap_fault_hook.cpp)  # the firmware's fault stop
  rprime_trap(trap_abort rprime::panic_host)                  # the test programs' panic
endif()

rprime_trap_test(arguments-arrive-intact WANT 0 COMMAND $<TARGET_FILE:trap_args> "two words" "100%[x],y")
rprime_trap_test(arguments-checked WANT 11 COMMAND $<TARGET_FILE:trap_args>)
rprime_trap_test(exit-status-propagates WANT 3 COMMAND $<TARGET_FILE:trap_status>)
rprime_trap_test(hang-fails WANT 124 CONTAINS "hung" TIMEOUT 3 COMMAND $<TARGET_FILE:trap_hang>)
rprime_trap_test(catch-failure-fails WANT 1 CONTAINS "FAILED"
  COMMAND $<TARGET_FILE:trap_catch_test> "a deliberately failing case")
rprime_trap_test(catch-pass-passes WANT 0 CONTAINS "All tests passed"
  COMMAND $<TARGET_FILE:trap_catch_test> "a passing case with spaces")
rprime_trap_test(catch-no-match-fails WANT nonzero
  COMMAND $<TARGET_FILE:trap_catch_test> -w NoTests "no such case")
if(RPRIME_BARE_METAL)
  rprime_trap_test(fault-fails WANT 254 CONTAINS "fault: exception" COMMAND $<TARGET_FILE:trap_fault>)
  rprime_trap_test(panic-fails WANT 253 CONTAINS "deliberate panic" COMMAND $<TARGET_FILE:trap_panic>)
  rprime_trap_test(fault-runs-the-stop-hook WANT 254 CONTAINS "fault hook: motors stopped"
    COMMAND $<TARGET_FILE:trap_fault_hook>)
  rprime_trap_test(host-panic-fails WANT nonzero CONTAINS "deliberate panic" COMMAND $<TARGET_FILE:trap_abort>)
else()
  rprime_trap_test(fault-fails WANT 139 CONTAINS "signal 11" COMMAND $<TARGET_FILE:trap_fault>)
endif()

# The targets' own tests.
# The Cortex-M programs' tests (rprime-linux's come from tests/targets).
if(RPRIME_BARE_METAL)
  add_subdirectory(${PROJECT_SOURCE_DIR}/targets/cortex-m/tests ${CMAKE_BINARY_DIR}/targets/cortex-m/tests)
endif()
