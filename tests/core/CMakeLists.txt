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
