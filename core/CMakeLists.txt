# rprime::core: freestanding (no heap, exceptions, RTTI, OS headers or
# floating point in the control path). Builds for the host and Cortex-M0.
# `panic` is declared in status.hpp but defined per target; on hosts link
# rprime::panic_host (control/src/panic_host.cpp).
add_library(rprime_core STATIC
  src/fuzzy.cpp
  src/state_encoder.cpp
  src/agent.cpp
  src/agent_counters.cpp
  src/agent_none.cpp
  src/interpolating_agent.cpp
  src/policy_image.cpp)
add_library(rprime::core ALIAS rprime_core)
target_include_directories(rprime_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(rprime_core PUBLIC cxx_std_20)
target_link_libraries(rprime_core PRIVATE rprime_freestanding_flags rprime_warnings)
