# Catch2 for cross builds (included by RprimeTesting when
# CMAKE_CROSSCOMPILING). Provides:
#   rprime_catch2                  INTERFACE target: the Catch2 v2 header
#                                  through a private include dir (a link to
#                                  /usr/include/catch2) and its newlib config
#   rprime_cross_test_setup(<exe>) what a cross test executable needs beyond
#                                  rprime_add_test's defaults
find_path(RPRIME_CATCH2_HEADER_DIR catch2/catch.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
find_file(RPRIME_CATCH_CMAKE Catch.cmake PATHS /usr/lib/cmake/Catch2 /usr/share/cmake/Catch2
  NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
if(NOT RPRIME_CATCH2_HEADER_DIR OR NOT RPRIME_CATCH_CMAKE)
  message(FATAL_ERROR "Catch2 v2 not found: install the Debian package catch2 (tools/install-deps build)")
endif()
include(${RPRIME_CATCH_CMAKE})

set(_rprime_catch2_inc ${CMAKE_BINARY_DIR}/rprime-catch2-include)
file(MAKE_DIRECTORY ${_rprime_catch2_inc})
if(NOT EXISTS ${_rprime_catch2_inc}/catch2)
  file(CREATE_LINK ${RPRIME_CATCH2_HEADER_DIR}/catch2 ${_rprime_catch2_inc}/catch2 SYMBOLIC)
endif()

add_library(rprime_catch2 INTERFACE)
target_include_directories(rprime_catch2 SYSTEM INTERFACE ${_rprime_catch2_inc})
if(RPRIME_BARE_METAL)
  # newlib has no POSIX signals; -Wno-psabi silences GCC's notes about the
  # ABI of std::pair/vector arguments changed in GCC 7.
  target_compile_definitions(rprime_catch2 INTERFACE CATCH_CONFIG_NO_POSIX_SIGNALS)
  target_compile_options(rprime_catch2 INTERFACE -Wno-psabi)
elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  target_compile_options(rprime_catch2 INTERFACE -Wno-psabi)
endif()
# GCC 12 at -Os/-O2 reports a replaced global operator delete calling free()
# on memory from the replaced operator new as "mismatched" (a false
# positive once both are inlined; tests/core/alloc_test.cpp). Test code
# only: the product code never allocates.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 11)
  target_compile_options(rprime_catch2 INTERFACE -Wno-mismatched-new-delete)
endif()

function(rprime_cross_test_setup name)
  if(RPRIME_BARE_METAL)
    target_link_libraries(${name} PRIVATE rprime_cortex_m_test_env)
  endif()
endfunction()
