// Runtime flavour of the on-target test programs: full newlib through
// librdimon (semihosting stdio, heap via sbrk). Link with
// --specs=rdimon.specs.
#include <cstdio>

#include "rprime/cortex_m/runtime.hpp"

extern "C" void initialise_monitor_handles();

extern "C" {

// Catch2 test names plus the program path and options.
char rprime_cmdline[1024] = {};
const std::size_t rprime_cmdline_size = sizeof rprime_cmdline;

void rprime_target_init() { initialise_monitor_handles(); }

void rprime_target_fini(int) {
  std::fflush(stdout);
  std::fflush(stderr);
}

void rprime_target_on_panic() {
  std::fflush(stdout);
  std::fflush(stderr);
}

}  // extern "C"
