// The firmware image for a board on the Pioneer's serial port: UART0 at
// 9600 8N1, SysTick milliseconds, the R' loop forever, fed to the MPS2
// watchdog once per completed pass (watchdog_timeout_ms: a pass that does
// not return in time gets the NMI's motor stop, then a reset). Flash: under QEMU
// the NOR fake in the NORFAKE region stands in for the part's flash (a
// driver for a real part implements store::nor_flash the same way).
// Try it against the simulator:
//   rprime-sim --tcp 8101 &   (see sim/)
//   qemu-system-arm -M mps2-an386 -nographic -kernel rprime_firmware
//     -serial tcp:127.0.0.1:8101 -semihosting-config enable=on,target=native
//   (one command line)
#include <cstdint>

#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/runtime.hpp"
#include "rprime/firmware/app.hpp"
#include "rprime/firmware/board.hpp"
#include "rprime/store/nor_flash.hpp"

namespace {

using namespace rprime;

constexpr std::size_t nor_sector = 2048;
constexpr std::size_t nor_sectors = 2;
// The NORFAKE region of ld/firmware.ld (64 KiB, outside the RAM budget).
extern "C" std::uint8_t __nor_fake_start[];
std::uint8_t* const g_nor = __nor_fake_start;

// The NMI after this long without a completed main-loop pass, the reset as
// long again. A pass takes one controller step (well under 1 ms) or a save
// (the erase: tens of ms on a NOR part); SIPs come every 100 ms. A silent
// robot is not the watchdog's business: the PSOS client stops the motors
// after its 1000 ms link timeout, and the passes go on.
constexpr std::uint32_t watchdog_timeout_ms = 500;
constexpr firmware::cmsdk_watchdog g_watchdog{firmware::mps2_watchdog};

firmware::cmsdk_uart* g_uart_for_panic = nullptr;

}  // namespace

// Best effort: a PSOS VEL 0 + RVEL 0 straight to the UART, every byte;
// then, with no debugger attached, a reset (the semihosting report would
// park the core).
extern "C" void rprime_target_on_panic() { firmware::stop_then_reset_unless_debugged(g_uart_for_panic); }

// A CPU fault stops the motors (and resets) the same way.
extern "C" void rprime_target_on_fault() { rprime_target_on_panic(); }

// The watchdog's first expiry: stop the motors, then its second expiry resets.
extern "C" void rprime_nmi_handler() {
  if (g_uart_for_panic == nullptr) firmware::system_reset();
  firmware::on_watchdog_nmi(*g_uart_for_panic, g_watchdog);
}

int main() {
  static firmware::cmsdk_uart uart{firmware::mps2_uart0, firmware::mps2_sysclk_hz, 9600};
  static firmware::systick_clock clock;
  static store::nor_flash_fake flash{g_nor, nor_sector, nor_sectors};
  static firmware::app app{uart, clock, flash};
  g_uart_for_panic = &uart;
  const firmware::reset_cause cause = firmware::reset_record::take();
  g_watchdog.start(firmware::mps2_sysclk_hz, watchdog_timeout_ms);
  firmware::systick_clock::start(firmware::mps2_sysclk_hz);
  if (cause == firmware::reset_cause::watchdog) {
    cortex_m::console::line("rprime: reset by the watchdog; watchdog resets since power-up ",
                            firmware::reset_record::watchdog_resets());
  }
  if (cause == firmware::reset_cause::panic) cortex_m::console::put("rprime: reset after a panic or fault\n");
  if (app.boot() != status::ok) panic("flash slots do not fit the device");
  cortex_m::console::put(app.stats().boot_status == status::ok ? "rprime: table from flash, generation "
                                                                : "rprime: no valid slot, zero table, generation ");
  cortex_m::console::put_u32(app.stats().boot_generation);
  cortex_m::console::put("\n");
  for (;;) {
    (void)app.run_once();
    g_watchdog.feed();
  }
}
