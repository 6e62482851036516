# Fault injection (label `faults`): the controller against the simulator
# through a fault-injecting PSOS proxy and a fault-injecting CAN port, and
# sonar faults in the simulator. Host only (they need the simulator).
if(NOT TARGET rprime_sim_psos OR NOT TARGET rprime_sim_can OR NOT TARGET rprime_control)
  return()
endif()

add_library(rprime_test_faults STATIC psos_fault_proxy.cpp can_fault_port.cpp)
target_include_directories(rprime_test_faults PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rprime_test_faults PUBLIC rprime::psos rprime::can rprime::sim rprime::hal PRIVATE rprime_warnings)

set(faults_libs rprime_test_faults rprime::sim_psos rprime::sim_can rprime::sim rprime::psos rprime::can
  rprime::control rprime::core rprime::panic_host rprime_test_fakes)
rprime_add_test(faults_psos_test LABELS faults SOURCES psos_faults_test.cpp LIBS ${faults_libs})
rprime_add_test(faults_can_test LABELS faults SOURCES can_faults_test.cpp LIBS ${faults_libs})

if(TARGET rprime_host)
  rprime_add_test(faults_sonar_test LABELS faults SOURCES sonar_faults_test.cpp
    LIBS rprime_host rprime::control rprime::core rprime::sim rprime::panic_host)
  rprime_add_test(faults_dropout_effect_test LABELS faults SOURCES dropout_effect_test.cpp
    LIBS rprime_host rprime::control rprime::core rprime::sim rprime::panic_host)
endif()

# The proxy as a program between two PTYs, and the real-PTY end-to-end test
# (rprime-sim -> rprime-fault-proxy -> controller).
if(TARGET rprime_posix AND TARGET rprime-sim)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(rprime-fault-proxy fault_proxy_main.cpp)
  target_link_libraries(rprime-fault-proxy PRIVATE rprime_test_faults rprime::posix CLI11::CLI11 rprime_warnings)
  rprime_add_test(faults_pty_test LABELS faults SOURCES pty_faults_test.cpp
    LIBS rprime::psos rprime::posix rprime::control rprime::core rprime::panic_host)
  target_compile_definitions(faults_pty_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>"
    RPRIME_FAULT_PROXY_EXE="$<TARGET_FILE:rprime-fault-proxy>")
  add_dependencies(faults_pty_test rprime-sim rprime-fault-proxy)
endif()
