// The firmware's watchdog path under QEMU: the board's watchdog armed with
// the firmware's timeout, the firmware's NMI handler (on_watchdog_nmi) on a
// CMSDK UART, then a main loop that hangs (stops feeding).
//   boot 1: arm, feed a few passes, hang. The NMI sends the panic stop on
//           UART1 (the wrapper's -serial none takes UART0; the test script
//           captures UART1) and waits; the second expiry resets.
//   boot 2: the reset record says "watchdog": print it, exit 0.
// Any other ending fails: no NMI or no reset (hang, status 124), a reset
// without the NMI (boot 2 sees power_on, status 1), a third boot (status 1).
#include <cstdint>

#include "rprime/cortex_m/console.hpp"
#include "rprime/firmware/board.hpp"

namespace {

using namespace rprime;

constexpr firmware::cmsdk_watchdog g_watchdog{firmware::mps2_watchdog};
firmware::cmsdk_uart* g_link = nullptr;
// Boots since QEMU started (no-init RAM: zero at power-on under QEMU).
[[gnu::section(".noinit")]] volatile std::uint32_t g_boots;

}  // namespace

extern "C" void rprime_nmi_handler() { firmware::on_watchdog_nmi(g_link, g_watchdog); }

int main() {
  namespace console = cortex_m::console;
  const firmware::reset_cause cause = firmware::reset_record::take();
  g_boots = g_boots + 1;
  console::line("watchdog_trip: boot ", g_boots);
  if (g_boots > 1) {
    const bool ok =
        cause == firmware::reset_cause::watchdog && g_boots == 2 && firmware::reset_record::watchdog_resets() == 1;
    console::put(ok ? "watchdog_trip: reset by the watchdog after its NMI\n"
                    : "FAILED: second boot without a watchdog reset record\n");
    return ok ? 0 : 1;
  }
  static firmware::cmsdk_uart uart{firmware::mps2_uart1, firmware::mps2_sysclk_hz, 9600};
  g_link = &uart;
  g_watchdog.start(firmware::mps2_sysclk_hz, firmware::watchdog_timeout_ms);
  for (int pass = 0; pass < 1000; ++pass) g_watchdog.feed();
  console::put("watchdog_trip: armed, the loop hangs\n");
  for (;;) {
  }
}
