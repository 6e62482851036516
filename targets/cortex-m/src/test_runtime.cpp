// Runtime flavour of the on-target test programs: full newlib through
// librdimon (semihosting stdio, heap via sbrk). Link with
// --specs=rdimon.specs.
#include <cstdio>

#include "rprime/cortex_m/runtime.hpp"

extern "C" void initialise_monitor_handles();

extern "C" void rprime_target_init() { initialise_monitor_handles(); }

extern "C" void rprime_target_fini(int) {
  std::fflush(stdout);
  std::fflush(stderr);
}

extern "C" void rprime_target_on_panic() {
  std::fflush(stdout);
  std::fflush(stderr);
}
