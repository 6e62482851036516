# rprime::core: freestanding (no heap, exceptions, RTTI, OS headers or
# floating point in the control path). Builds for the host and Cortex-M0.
# `panic` is declared in status.hpp but defined per target; on hosts link
# rprime::panic_host (control/src/panic_host.cpp).
rprime_add_library(rprime_core ALIAS core FREESTANDING
  SOURCES
    src/fuzzy.cpp
    src/state_encoder.cpp
    src/agent.cpp
    src/agent_counters.cpp
    src/agent_none.cpp
    src/agent_shielded.cpp
    src/turn_encoder.cpp
    src/interpolating_agent.cpp
    src/policy_image.cpp)
