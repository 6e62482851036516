// The board firmware's panic and fault hooks (stop_then_reset_unless_debugged,
// as in main_board.cpp) on UART0, then a deliberate panic, or a CPU fault
// with the argument "fault" (always, when built with PANIC_RESET_FAULT:
// the image panic_reset_fault).
// Under QEMU's semihosting (a harness is present) the hooks send the stop
// and return: the run reports and exits 253 (panic) or 254 (fault) as
// before. Without semihosting (a board on its own) the startup's
// SYS_GET_CMDLINE traps, the run gets no arguments (so it panics), and the
// hook resets after the stop; with qemu -no-reboot the reset ends QEMU with
// status 0 (see panic-reset).
#include <cstring>

#include "rprime/cortex_m/runtime.hpp"
#include "rprime/firmware/board.hpp"

namespace {

rprime::firmware::cmsdk_uart* g_uart = nullptr;

}  // namespace

extern "C" void rprime_target_on_panic() { rprime::firmware::stop_then_reset_unless_debugged(g_uart); }
extern "C" void rprime_target_on_fault() { rprime_target_on_panic(); }

int main(int argc, char** argv) {
  static rprime::firmware::cmsdk_uart uart{rprime::firmware::mps2_uart0, rprime::firmware::mps2_sysclk_hz, 9600};
  g_uart = &uart;
#if defined(PANIC_RESET_FAULT)
  __builtin_trap();
#endif
  if (argc > 1 && std::strcmp(argv[1], "fault") == 0) __builtin_trap();
  rprime::core::panic("deliberate panic from panic_reset");
}
