// A CPU fault must fail the run. Bare metal: an undefined instruction
// (UsageFault, escalated to HardFault) ends in the fault handler, status
// 254. Linux: a store through a null pointer, SIGSEGV.
#include <cstdint>

int main() {
#if defined(__linux__)
  volatile std::uint32_t* volatile target = nullptr;  // the compiler cannot see it is null
  *target = 1;
#else
  __builtin_trap();
#endif
  return 0;
}
