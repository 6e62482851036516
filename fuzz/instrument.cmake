# Included by the top-level CMakeLists.txt before any target when
# RPRIME_BUILD_FUZZ is ON: every library is compiled with libFuzzer's
# coverage instrumentation and ASan + UBSan, so the fuzzers (fuzz/) see
# inside the code they drive. Clang only (libFuzzer is part of
# libclang-rt-14-dev). A fuzz build is its own build directory (fuzz/run
# makes build/fuzz); it is not meant for the test suite or the programs.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RPRIME_BUILD_FUZZ needs clang (libFuzzer): configure with "
    "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++, or use fuzz/run")
endif()
if(CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "RPRIME_BUILD_FUZZ is for host builds only")
endif()
set(RPRIME_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the fuzz build (-fsanitize=...)")
add_compile_options(-fsanitize=fuzzer-no-link,${RPRIME_FUZZ_SANITIZERS} -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=${RPRIME_FUZZ_SANITIZERS})
