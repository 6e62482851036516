rprime_add_test(psos_codec_test LABELS psos
  SOURCES codec_test.cpp parser_test.cpp p2os_sip_test.cpp
  LIBS rprime::psos rprime_test_fakes)
rprime_add_test(psos_client_test LABELS psos
  SOURCES client_test.cpp
  LIBS rprime::psos rprime_test_fakes)
if(TARGET rprime_sim_psos)
  rprime_add_test(psos_server_test LABELS psos
    SOURCES server_test.cpp
    LIBS rprime::sim_psos rprime::psos rprime_test_fakes)
endif()
if(TARGET rprime_posix)
  rprime_add_test(psos_posix_test LABELS psos
    SOURCES posix_test.cpp tcp_session_test.cpp posix_os_test.cpp
    LIBS rprime::posix rprime_test_fakes)
endif()
if(TARGET rprime-sim AND TARGET rprime_posix AND TARGET rprime_control)
  rprime_add_test(psos_pty_test LABELS psos
    SOURCES pty_integration_test.cpp
    LIBS rprime::psos rprime::posix rprime::control rprime::core rprime::panic_host rprime_test_fakes)
  target_compile_definitions(psos_pty_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(psos_pty_test rprime-sim)
  rprime_add_test(psos_tcp_server_test LABELS psos sim
    SOURCES tcp_server_test.cpp
    LIBS rprime::psos rprime::posix rprime_test_fakes)
  target_compile_definitions(psos_tcp_server_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(psos_tcp_server_test rprime-sim)
  rprime_add_test(psos_tcp_test LABELS psos
    SOURCES tcp_integration_test.cpp
    LIBS rprime::psos rprime::posix rprime_test_fakes)
  target_compile_definitions(psos_tcp_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(psos_tcp_test rprime-sim)
endif()
if(TARGET rprime-sim AND TARGET rprime_host)
  rprime_add_test(psos_cli_eval_tcp_test LABELS psos
    SOURCES cli_eval_tcp_test.cpp
    LIBS rprime_host rprime::posix rprime::panic_host)
  target_compile_definitions(psos_cli_eval_tcp_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(psos_cli_eval_tcp_test rprime-sim)
  rprime_add_test(psos_cli_p2os_tcp_test LABELS psos cli
    SOURCES cli_p2os_tcp_test.cpp
    LIBS rprime_host rprime::posix rprime::panic_host)
  target_compile_definitions(psos_cli_p2os_tcp_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(psos_cli_p2os_tcp_test rprime-sim)
endif()
if(TARGET rprime_host)
  rprime_add_test(psos_stale_link_cli_test LABELS psos cli
    SOURCES stale_link_cli_test.cpp
    LIBS rprime_host rprime::posix rprime::panic_host)
endif()

# hal/psos is freestanding: it builds for a Cortex-M0 with no heap,
# exceptions or floating point (skipped without arm-none-eabi-g++).
add_test(NAME psos_cortex_m0_freestanding
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_freestanding.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/m0)
set_tests_properties(psos_cortex_m0_freestanding PROPERTIES LABELS psos SKIP_RETURN_CODE 77)
