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

