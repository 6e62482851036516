# Crash safety and input hardening, label `persist`: SIGKILL of
# checkpointing `rprime train`, power cuts in the two-slot flash store,
# the TCP bind address, world-include containment and input-size bounds.
rprime_add_test(persist_kill_test LABELS persist
  SOURCES kill_test.cpp
  LIBS rprime_host rprime::panic_host)
target_compile_definitions(persist_kill_test PRIVATE RPRIME_BIN="$<TARGET_FILE:rprime>")
add_dependencies(persist_kill_test rprime)
# 50 kills at ctest time (~30 s in a Debug build); tools/kill-test sets
# RPRIME_KILLS=200.
target_compile_definitions(persist_kill_test PRIVATE RPRIME_DEFAULT_KILLS=50)

rprime_add_test(persist_flash_test LABELS persist
  SOURCES flash_cut_test.cpp
  LIBS rprime::store rprime::core rprime::panic_host)

if(TARGET rprime-sim)
  rprime_add_test(persist_surface_test LABELS persist
    SOURCES surface_test.cpp
    LIBS rprime_host rprime::panic_host rprime::posix rprime::sim)
  target_compile_definitions(persist_surface_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(persist_surface_test rprime-sim)
endif()

# The thread-using code (label `threads`: one label only, catch_discover_tests
# takes one), also run under ThreadSanitizer (.ci/stages/22-tsan.sh).
rprime_add_test(persist_threads_test LABELS threads
  SOURCES threads_test.cpp
  LIBS rprime_host rprime::panic_host)
