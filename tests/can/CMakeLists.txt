# CAN tests. Label `can`: host-side logic on fakes::fake_can_port and a
# manual clock (also built and run by the cross targets). Label `vcan`: the
# real SocketCAN path (tests/vcan), host builds only.
rprime_add_test(can_codec_test LABELS can
  SOURCES codec_test.cpp
  LIBS rprime::can)
rprime_add_test(can_assembler_test LABELS can
  SOURCES sensor_assembler_test.cpp
  LIBS rprime::can)
rprime_add_test(can_link_test LABELS can
  SOURCES robot_link_test.cpp
  LIBS rprime::can rprime_test_fakes)

if(CMAKE_CROSSCOMPILING)
  return()
endif()

rprime_add_test(can_dbc_test LABELS can
  SOURCES dbc_test.cpp
  LIBS rprime::can_dbc)
target_compile_definitions(can_dbc_test PRIVATE RPRIME_CAN_DBC_FILE="${RPRIME_CAN_DBC}")

if(TARGET rprime_socketcan)
  rprime_add_test(can_socketcan_test LABELS can
    SOURCES socketcan_port_test.cpp
    LIBS rprime::socketcan)
endif()

if(TARGET rprime_sim_can)
  rprime_add_test(can_sim_robot_test LABELS can sim
    SOURCES can_robot_test.cpp
    LIBS rprime::sim_can rprime::can rprime::control rprime::core rprime::panic_host rprime_test_fakes)
endif()

# The real-kernel tests live in tests/vcan (label vcan).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/vcan ${CMAKE_CURRENT_BINARY_DIR}/vcan)

# hal/can is freestanding (Cortex-M0, no heap/exceptions/float), and only
# socketcan_port_linux.cpp includes <linux/can*.h>.
add_test(NAME can_cortex_m0_freestanding
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_freestanding.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/m0)
set_tests_properties(can_cortex_m0_freestanding PROPERTIES LABELS can SKIP_RETURN_CODE 77)
