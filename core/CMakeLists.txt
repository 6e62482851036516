# rprime::core: freestanding (no heap, exceptions, RTTI, OS headers or
# floating point in the control path). Builds for the host and Cortex-M0.
add_library(rprime_core INTERFACE)
add_library(rprime::core ALIAS rprime_core)
target_include_directories(rprime_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(rprime_core INTERFACE cxx_std_20)
