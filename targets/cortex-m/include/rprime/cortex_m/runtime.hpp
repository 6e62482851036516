// The Cortex-M runtime shared by the firmware and the on-target test
// programs: vector table, reset handler (.data/.bss set-up, FPU enable on
// FPU builds, stack painting, static constructors, argc/argv from
// semihosting) and fault handlers that exit with exit_fault.
//
// Every program links exactly one "flavour" object that defines the hooks
// and the command-line buffer below:
//   src/test_runtime.cpp  full newlib via rdimon (stdio, heap); the test
//                         programs take rprime::core::panic from
//                         rprime::panic_host (stderr + abort(), which
//                         exits non-zero under rdimon)
//   src/bare_runtime.cpp  no C library I/O, no heap; also defines the
//                         target's rprime::core::panic (firmware, probes)
#pragma once

#include <cstddef>

extern "C" {
// Called by the reset handler after .data/.bss are set up and before the
// static constructors run.
void rprime_target_init();
// Called with main()'s return value before the program exits through
// semihosting; flush output here.
void rprime_target_fini(int status);
// Called by rprime::core::panic before it reports and exits (e.g. stop the
// motors). Must not panic itself.
void rprime_target_on_panic();
// Called by the fault handler (HardFault, NMI, ...) before it reports and
// exits: stop the motors here. Runs in handler mode: no stdio, no heap, must
// not fault. Weak default (startup.cpp): does nothing.
void rprime_target_on_fault();
// The NMI handler (on MPS2, the CMSDK watchdog's interrupt): a program may
// define it. Weak default (startup.cpp): the fault handler (exit_fault).
void rprime_nmi_handler();
// Buffer for the semihosting command line (argv points into it).
extern char rprime_cmdline[];
extern const std::size_t rprime_cmdline_size;  // bytes of rprime_cmdline
}

namespace rprime::cortex_m {

// Bytes of the reserved stack region ever written since reset, measured
// by scanning the painted pattern (0xA5A5A5A5) from the stack limit up.
// Returns: the high-water mark in bytes; stack_size() if it overflowed.
std::size_t stack_high_water();

// Size of the reserved stack region in bytes (linker symbol __stack_size).
std::size_t stack_size();

}  // namespace rprime::cortex_m
