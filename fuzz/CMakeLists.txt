# libFuzzer targets (issue 8), one executable per target: <name>_fuzz.
# Configured only with RPRIME_BUILD_FUZZ (clang; fuzz/instrument.cmake has
# already instrumented every library). Build and run them with fuzz/run.
#
# `fuzz_all` builds every target. Each target's seed corpus is
# fuzz/corpus/<name>/, its dictionary (if any) fuzz/dict/<name>.dict.
add_custom_target(fuzz_all)

set(_fuzz_include ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)

function(rprime_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_fuzz src/${name}_fuzz.cpp ${F_SOURCES})
  target_include_directories(${name}_fuzz PRIVATE ${_fuzz_include})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS} rprime_warnings)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${name}_fuzz)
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
  target_compile_definitions(world_toml_fuzz PRIVATE RPRIME_FUZZ_WORLDS_DIR="${PROJECT_SOURCE_DIR}/sim/worlds")
endif()
# The host's policy-file code without the rest of the CLI (its two sources
# only: rprime_host would pull CLI11, JSON and every link into the build).
rprime_add_fuzzer(policy_image
  SOURCES ${PROJECT_SOURCE_DIR}/targets/host/src/policy_file.cpp ${PROJECT_SOURCE_DIR}/targets/host/src/atomic_file.cpp
  LIBS rprime::core rprime::control rprime::hal rprime::panic_host)
target_include_directories(policy_image_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/targets/host/include)

# Seed generator for the CAN targets (fuzz/tools/make_corpus.py runs it).
if(TARGET rprime_sim_can)
  add_executable(can_seeds src/can_seeds.cpp)
  target_include_directories(can_seeds PRIVATE ${_fuzz_include})
  target_link_libraries(can_seeds PRIVATE rprime::sim_can rprime::can rprime::sim rprime::panic_host rprime_warnings)
  add_dependencies(fuzz_all can_seeds)
endif()
