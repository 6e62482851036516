cmake_minimum_required(VERSION 3.25)
project(rprime VERSION 0.1.0 DESCRIPTION "R'-learning collision avoidance controller" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Bare-metal cross builds (CMAKE_SYSTEM_NAME Generic) get the freestanding
# parts only: core, the portable HAL pieces, the controller loop, the
# firmware and the cross-runnable tests.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(RPRIME_BARE_METAL ON)
else()
  set(RPRIME_BARE_METAL OFF)
endif()

# 32-bit Linux (armhf): 64-bit file offsets everywhere. Without them glibc's
# readdir() fails with EOVERFLOW on ext4 (its directory cookies are 64-bit
# hashes), so a directory scan sees no entries, and files over 2 GiB cannot
# be opened.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SIZEOF_VOID_P EQUAL 4)
  add_compile_definitions(_FILE_OFFSET_BITS=64)
endif()

option(RPRIME_WERROR "Treat warnings as errors" OFF)
option(RPRIME_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RPRIME_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(RPRIME_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; instruments every library)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RprimeWarnings)
include(RprimeLibrary)
if(RPRIME_BUILD_FUZZ)
  include(fuzz/instrument.cmake)  # before any target: the libraries get the fuzzer's instrumentation
endif()

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(control)
if(NOT CMAKE_CROSSCOMPILING)  # the simulator is host-only (bare metal and embedded Linux skip it)
  add_subdirectory(sim)
  add_subdirectory(experiment)  # the research harness, on core, control and sim
endif()
add_subdirectory(targets)

if(RPRIME_BUILD_TESTS)
  enable_testing()
  include(RprimeTesting)
  add_subdirectory(tests)
endif()

if(RPRIME_BUILD_BENCH AND NOT RPRIME_BARE_METAL)
  add_subdirectory(bench)
endif()
# libFuzzer targets; in a host test build, their corpus replays (label fuzz).
if(RPRIME_BUILD_FUZZ OR (RPRIME_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING))
  add_subdirectory(fuzz)
endif()
if(RPRIME_BUILD_BENCH AND RPRIME_BARE_METAL)
  add_subdirectory(bench/cortex-m)  # bench-only probes, run by bench/run
endif()

# Install and export rules: headers, static libraries, programs, the CMake
# package (find_package(rprime)) and rprime.pc. After every target exists.
include(RprimeInstall)
if(NOT RPRIME_BARE_METAL)
  include(RprimeDataDir)
endif()
