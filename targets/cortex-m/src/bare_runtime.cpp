// Runtime flavour of the firmware and other heap-free programs: no C
// library I/O, no heap, no exceptions. Link with --specs=nano.specs and no
// syscall stubs: anything that reaches for malloc (newlib's printf, a
// throw) then fails to link on the missing _sbrk, and the ELF's symbol
// check (tools/check-core-symbols) catches the rest.
#include <cstddef>

#include "rprime/core/status.hpp"
#include "rprime/cortex_m/runtime.hpp"
#include "rprime/cortex_m/semihosting.hpp"

extern "C" {

// The program path and a few options (the QEMU tests pass host paths:
// about 200 bytes from a checkout path of 30; longer exits 2 at startup).
char rprime_cmdline[320] = {};
const std::size_t rprime_cmdline_size = sizeof rprime_cmdline;

void rprime_target_init() {}
void rprime_target_fini(int) {}

// The program supplies its own to stop the motors; this default does
// nothing.
[[gnu::weak]] void rprime_target_on_panic() {}

// Called through a vtable slot of a pure virtual function: a bug.
[[noreturn]] void __cxa_pure_virtual() { rprime::core::panic("pure virtual call"); }

// The firmware never returns from main: static destructors are never run,
// so they are not registered (newlib's version may allocate).
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }

}  // extern "C"

// A class with a virtual destructor gets a "deleting destructor" in its
// vtable that calls operator delete even if nothing is ever heap-allocated.
// There is no heap: reaching it is a bug. (operator new is deliberately not
// defined, so `new` fails to link.)
void operator delete(void*) noexcept { rprime::core::panic("operator delete without a heap"); }
void operator delete(void*, std::size_t) noexcept { rprime::core::panic("operator delete without a heap"); }

namespace rprime::core {

// The target's panic: stop the motors (rprime_target_on_panic), report
// over semihosting, exit with exit_panic. Without a debugger the
// semihosting calls do nothing and the exit parks the core; the board
// firmware's hook resets before that (firmware::stop_then_reset_unless_debugged).
void panic(const char* reason) {
  rprime_target_on_panic();
  cortex_m::semihosting::write0("\npanic: ");
  cortex_m::semihosting::write0(reason != nullptr ? reason : "(no reason)");
  cortex_m::semihosting::write0("\n");
  cortex_m::semihosting::exit(cortex_m::exit_panic);
}

}  // namespace rprime::core
