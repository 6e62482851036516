# Tests of the rprime host program (label `cli`).
rprime_add_test(cli_units_test LABELS cli
  SOURCES stats_test.cpp csv_test.cpp atomic_file_test.cpp result_test.cpp teacher_test.cpp metrics_test.cpp policy_file_test.cpp
          outputs_test.cpp verdict_test.cpp shield_plan_test.cpp learner_check_test.cpp
  LIBS rprime_host rprime::panic_host)

rprime_add_test(cli_eval_report_test LABELS cli
  SOURCES eval_report_test.cpp eval_metrics_test.cpp teacher_reference_test.cpp
  LIBS rprime_host rprime::panic_host)

rprime_add_test(cli_e2e_test LABELS cli
  SOURCES cli_e2e_test.cpp
  LIBS rprime_host rprime::panic_host)

rprime_add_test(cli_export_table_test LABELS cli
  SOURCES export_table_test.cpp
  LIBS rprime_host rprime::panic_host)
target_compile_definitions(cli_export_table_test PRIVATE RPRIME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

rprime_add_test(cli_learning_test LABELS cli
  SOURCES learning_test.cpp
  LIBS rprime_host rprime::panic_host)

# Statistics against scipy.stats: a plain program, skipped (exit 77) with a
# message when /usr/bin/python3 has no scipy.
add_executable(cli_stats_vs_scipy stats_vs_scipy.cpp)
target_link_libraries(cli_stats_vs_scipy PRIVATE rprime_host rprime::panic_host rprime_warnings nlohmann_json::nlohmann_json)
target_compile_definitions(cli_stats_vs_scipy PRIVATE
  RPRIME_SCIPY_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scipy_stats.py"
  RPRIME_PYTHON="/usr/bin/python3")
add_test(NAME cli_stats_vs_scipy COMMAND cli_stats_vs_scipy ${CMAKE_CURRENT_BINARY_DIR}/stats_cases.json)
set_tests_properties(cli_stats_vs_scipy PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

# The CLI binary itself: --help works and bad flags exit 2 (argv parsing
# through main()).
add_test(NAME cli_binary_help COMMAND rprime --help)
add_test(NAME cli_binary_bad_flag COMMAND rprime train --no-such-flag)
set_tests_properties(cli_binary_help PROPERTIES LABELS cli)
set_tests_properties(cli_binary_bad_flag PROPERTIES LABELS cli WILL_FAIL TRUE)

# Sweeps across machines: --emit-jobs -> GNU parallel -> --merge equals the
# in-process sweep byte for byte.
add_test(NAME cli_emit_parallel_merge COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/emit_merge_test.sh $<TARGET_FILE:rprime>)
set_tests_properties(cli_emit_parallel_merge PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

# The learning-curve criterion, on seeds the sweep never used.
rprime_add_test(cli_learning_curve_test LABELS cli
  SOURCES learning_curve_test.cpp
  LIBS rprime_host rprime::panic_host)

# Signals on real links (rprime-sim over a pty and TCP): SIGHUP/SIGTERM stop,
# CLOSE and save with exit 129/143; Ctrl-C while the link is down exits at
# once; rprime-linux's SIGHUP and a FIFO --load.
if(TARGET rprime-sim AND TARGET rprime-linux)
  add_test(NAME cli_signals
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh $<TARGET_FILE:rprime> $<TARGET_FILE:rprime-sim>
            $<TARGET_FILE:rprime-linux>)
  set_tests_properties(cli_signals PROPERTIES LABELS "cli;linux" TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# A checkpoint onto a full disk (a full tmpfs in a private mount namespace)
# after a link loss: reported as not saved, exit 1.
if(TARGET rprime-sim)
  add_test(NAME cli_full_disk
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh $<TARGET_FILE:rprime> $<TARGET_FILE:rprime-sim>)
  set_tests_properties(cli_full_disk PROPERTIES LABELS "cli;persist" TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()

# A dense .map under address-space limits (ulimit -v): train succeeds with
# every output or fails with "out of memory", exit 1 and no outputs;
# rprime-sim too. Sanitizer builds cannot run under ulimit -v: skipped.
if(TARGET rprime-sim)
  set(rprime_oom_mode "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR RPRIME_BUILD_FUZZ)  # the fuzz build adds its sanitizers as options
    set(rprime_oom_mode sanitized)
  endif()
  add_test(NAME cli_out_of_memory
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_memory.sh $<TARGET_FILE:rprime> $<TARGET_FILE:rprime-sim> ${rprime_oom_mode})
  set_tests_properties(cli_out_of_memory PROPERTIES LABELS "cli;sim" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# A careless user's inputs (FIFOs, unplaceable worlds, unwritable or
# clashing outputs, impossible tables, misleading flags).
rprime_add_test(cli_careless_user_test LABELS cli persist
  SOURCES careless_user_test.cpp
  LIBS rprime_host rprime::panic_host)

# The recommended learner's behaviour goals on the validation world (fresh
# seeds, thresholds in the file). A behaviour test: CI's release-speed test
# stage runs it; the sanitizer stage skips it (20-asan.sh).
rprime_add_test(cli_roaming_test LABELS learning
  SOURCES roaming_test.cpp
  LIBS rprime_host rprime::panic_host)
