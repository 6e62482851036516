# Core tests (label `core`). Host-only facilities are avoided so that the
# cross builds (Cortex-M under QEMU, qemu-user) run the same binaries.
set(core_test_libs rprime::core rprime::panic_host)

rprime_add_test(core_fixed_test LABELS core SOURCES fixed_test.cpp LIBS ${core_test_libs})
rprime_add_test(core_fuzzy_test LABELS core
  SOURCES fuzzy_test.cpp state_encoder_test.cpp LIBS ${core_test_libs})
rprime_add_test(core_agent_test LABELS core
  SOURCES agent_test.cpp golden_test.cpp reference_test.cpp LIBS ${core_test_libs})
rprime_add_test(core_image_test LABELS core SOURCES policy_image_test.cpp LIBS ${core_test_libs})
# controller<Encoder, telemetry>: the lean modes learn bit for bit as the full one.
rprime_add_test(core_telemetry_test LABELS core SOURCES telemetry_test.cpp LIBS ${core_test_libs})
# Variants beyond the paper on the paper's encoder (interpolation, DiffQ, phi^k, rho0, annealing, v2 images).
rprime_add_test(core_variants_test LABELS core SOURCES variants_test.cpp LIBS ${core_test_libs})
# The roaming learner's turn memory and shield (turn_memory_encoder, roaming_controller).
rprime_add_test(core_turn_encoder_test LABELS core SOURCES turn_encoder_test.cpp LIBS ${core_test_libs})
# The rules written once: the one-neighbour interpolated step is the crisp step.
rprime_add_test(core_rules_test LABELS core SOURCES rules_test.cpp LIBS ${core_test_libs})
# The interpolated and the shielded step, pinned by table CRC for every rule family.
rprime_add_test(core_step_pins_test LABELS core SOURCES step_pins_test.cpp LIBS ${core_test_libs})
# docs/PORTING.md's encoder example, extracted as written (the fenced block
# after its <!-- porting-encoder-example --> marker).
set(porting_md ${PROJECT_SOURCE_DIR}/docs/PORTING.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${porting_md})
file(READ ${porting_md} porting_text)
string(FIND "${porting_text}" "<!-- porting-encoder-example -->\n```cpp\n" porting_at)
if(porting_at EQUAL -1)
  message(FATAL_ERROR "docs/PORTING.md: no <!-- porting-encoder-example --> block")
endif()
string(SUBSTRING "${porting_text}" ${porting_at} -1 porting_text)
string(FIND "${porting_text}" "```cpp\n" porting_open)
math(EXPR porting_open "${porting_open} + 7")
string(SUBSTRING "${porting_text}" ${porting_open} -1 porting_text)
string(FIND "${porting_text}" "\n```" porting_close)
string(SUBSTRING "${porting_text}" 0 ${porting_close} porting_code)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/porting_encoder.hpp.in "// Extracted from docs/PORTING.md.\n#pragma once\n${porting_code}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/porting_encoder.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/porting_encoder.hpp COPYONLY)
rprime_add_test(core_porting_encoder_test LABELS core SOURCES porting_encoder_test.cpp LIBS ${core_test_libs})
target_include_directories(core_porting_encoder_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The host's per-mm table encoder against the computing one (20 KB object).
rprime_add_test(core_table_encoder_test LABELS core SOURCES table_encoder_test.cpp LIBS ${core_test_libs})
# 262 KB of table: its own executable so small targets can leave it out.
rprime_add_test(core_seven_test LABELS core SOURCES seven_signal_test.cpp LIBS ${core_test_libs})
rprime_add_test(core_fuzzy_seven_test LABELS core SOURCES fuzzy_seven_test.cpp LIBS ${core_test_libs})
# Replaces the global allocator: keep it its own executable.
rprime_add_test(core_alloc_test LABELS core SOURCES alloc_test.cpp LIBS ${core_test_libs})

# No heap or exceptions in the host core library (the Cortex-M0 build adds
# --no-float with arm-none-eabi-nm).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME core_symbols
    COMMAND ${PROJECT_SOURCE_DIR}/tools/check-core-symbols ${CMAKE_NM} $<TARGET_FILE:rprime_core>)
  set_tests_properties(core_symbols PROPERTIES LABELS core)
  # The check must be able to fail: a library using new, malloc and throw.
  add_library(core_symbols_bad STATIC symbols_bad.cpp)
  add_test(NAME core_symbols_detects_heap
    COMMAND ${PROJECT_SOURCE_DIR}/tools/check-core-symbols ${CMAKE_NM} $<TARGET_FILE:core_symbols_bad>)
  set_tests_properties(core_symbols_detects_heap PROPERTIES LABELS core WILL_FAIL TRUE)
endif()
