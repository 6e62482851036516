# libFuzzer targets, one executable per target.
#
# Two builds of the same target sources:
#   RPRIME_BUILD_FUZZ (clang; fuzz/instrument.cmake has instrumented every
#     library): <name>_fuzz, linked with libFuzzer. Build and run them with
#     fuzz/run; `fuzz_all` builds every one.
#   any host build with tests: <name>_replay, the same code with
#     src/replay_main.cpp, and a ctest test per target (label fuzz) that
#     replays the seeds fuzz/corpus/<name>/ and the saved crash inputs
#     fuzz/regressions/<name>/ (under the asan preset: ASan + UBSan).
#   both, when a fuzz build also has tests (preset sanitize, CI's one
#     sanitizer build: its test suite and its fuzzers from one compile).
# Each target's dictionary (if any) is fuzz/dict/<name>.dict.
if(RPRIME_BUILD_FUZZ)
  add_custom_target(fuzz_all)
endif()

set(_fuzz_include ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)

function(rprime_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  set(exes)
  if(RPRIME_BUILD_FUZZ)
    set(exe ${name}_fuzz)
    add_executable(${exe} src/${name}_fuzz.cpp ${F_SOURCES})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all ${exe})
    list(APPEND exes ${exe})
  endif()
  if(NOT RPRIME_BUILD_FUZZ OR RPRIME_BUILD_TESTS)
    set(exe ${name}_replay)
    add_executable(${exe} src/${name}_fuzz.cpp src/replay_main.cpp ${F_SOURCES})
    set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay:${name} COMMAND ${exe} ${dirs})
    set_tests_properties(fuzz_replay:${name} PROPERTIES LABELS fuzz)
    list(APPEND exes ${exe})
  endif()
  foreach(exe IN LISTS exes)
    target_include_directories(${exe} PRIVATE ${_fuzz_include})
    target_link_libraries(${exe} PRIVATE ${F_LIBS} rprime_warnings)
  endforeach()
endfunction()

rprime_add_fuzzer(psos_parser LIBS rprime::psos)
rprime_add_fuzzer(psos_client LIBS rprime::psos)
rprime_add_fuzzer(can_frames LIBS rprime::can)
rprime_add_fuzzer(can_link LIBS rprime::can)
if(TARGET rprime_sim_world)
  rprime_add_fuzzer(psos_server LIBS rprime::sim_psos rprime::sim rprime::psos rprime::panic_host)
  rprime_add_fuzzer(world_toml LIBS rprime::sim rprime::panic_host)
  rprime_add_fuzzer(robot_toml LIBS rprime::sim rprime::panic_host)
  rprime_add_fuzzer(aria_map LIBS rprime::sim rprime::panic_host)
endif()
if(TARGET rprime_sim_can)
  rprime_add_fuzzer(can_robot LIBS rprime::sim_can rprime::can rprime::sim rprime::panic_host)
  foreach(exe world_toml_fuzz world_toml_replay)
    if(TARGET ${exe})
      target_compile_definitions(${exe} PRIVATE RPRIME_FUZZ_WORLDS_DIR="${PROJECT_SOURCE_DIR}/sim/worlds")
    endif()
  endforeach()
endif()
# The host's policy files through rprime_host (its policy_file.cpp and
# whatever it needs), and the experiment library's run files.
if(TARGET rprime_host)
  rprime_add_fuzzer(policy_image LIBS rprime_host rprime::core rprime::panic_host)
  rprime_add_fuzzer(run_json LIBS rprime::experiment rprime::panic_host)
endif()

# Seed generator for the CAN targets (fuzz/tools/make_corpus.py runs it).
# Also in every host build with tests, so the compile databases (and with
# them tools/lint's clang-tidy) and the warnings-as-errors build cover it.
if(TARGET rprime_sim_can)
  add_executable(can_seeds src/can_seeds.cpp)
  target_include_directories(can_seeds PRIVATE ${_fuzz_include})
  target_link_libraries(can_seeds PRIVATE rprime::sim_can rprime::can rprime::sim rprime::panic_host rprime_warnings)
  if(RPRIME_BUILD_FUZZ)
    add_dependencies(fuzz_all can_seeds)
  endif()
endif()
