# rprime_add_test(<name> LABELS <area>... SOURCES <src>... [LIBS <lib>...])
#
# One Catch2 executable; every TEST_CASE becomes its own ctest test through
# catch_discover_tests, labelled with LABELS (core, hal, sim, psos, can, ...).
# Catch2's main is compiled once (rprime_catch_main) and shared.
#
# Cross builds (toolchain/*.cmake) do not call find_package(Catch2): its
# -isystem /usr/include would let the host's glibc headers shadow the
# target's. They use the header through rprime_catch2 (RprimeCrossTesting)
# and run every test through CMAKE_CROSSCOMPILING_EMULATOR.
if(CMAKE_CROSSCOMPILING)
  include(RprimeCrossTesting)
  set(RPRIME_CATCH2_TARGET rprime_catch2)
else()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  set(RPRIME_CATCH2_TARGET Catch2::Catch2)
endif()

if(NOT TARGET rprime_catch_main)
  add_library(rprime_catch_main OBJECT ${PROJECT_SOURCE_DIR}/tests/catch_main.cpp)
  target_link_libraries(rprime_catch_main PUBLIC ${RPRIME_CATCH2_TARGET})
endif()

function(rprime_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE rprime_catch_main ${RPRIME_CATCH2_TARGET} rprime_warnings ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(CMAKE_CROSSCOMPILING)
    rprime_cross_test_setup(${name})
  endif()
  catch_discover_tests(${name}
    TEST_PREFIX "${name}:"
    EXTRA_ARGS -w NoTests
    PROPERTIES LABELS "${T_LABELS}")
endfunction()
