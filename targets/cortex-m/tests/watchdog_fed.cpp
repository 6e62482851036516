// A fed watchdog never fires; starved, it does. The board's watchdog armed
// with the firmware's timeout (500 ms), then TICKS control ticks of
// PERIOD_MS each (SysTick milliseconds), fed once per completed tick as the
// firmware does; then no more feeding.
//   watchdog_fed TICKS PERIOD_MS
//   boot 1: the fed ticks; then it notes "fed phase done" in no-init RAM
//           and stops feeding. The watchdog's NMI (the firmware's
//           on_watchdog_nmi) and its second expiry reset the board.
//   boot 2: exits 0 only if the reset came from the watchdog and after the
//           fed phase; "FAILED: ... while fed" (status 1) if it fired during
//           it. With no working watchdog there is no reset (status 124).
// Run it under -icount, so that QEMU's time is the instruction count.
#include <cstdint>

#include "rprime/cortex_m/args.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/firmware/board.hpp"

namespace {

using namespace rprime;
namespace console = cortex_m::console;

constexpr std::uint32_t fed_phase_done = 0xFEDD0000u;
constexpr firmware::cmsdk_watchdog g_watchdog{firmware::mps2_watchdog};
firmware::cmsdk_uart* g_link = nullptr;
// Set after the fed phase of boot 1; read by boot 2.
[[gnu::section(".noinit")]] volatile std::uint32_t g_fed_phase;

int second_boot() {
  const bool after_fed_phase = g_fed_phase == fed_phase_done;
  g_fed_phase = 0;
  if (!after_fed_phase) {
    console::put("FAILED: the watchdog fired while fed\n");
    return 1;
  }
  console::put("watchdog_fed: never fired while fed; fired and reset once starved\n");
  return 0;
}

}  // namespace

extern "C" void rprime_nmi_handler() { firmware::on_watchdog_nmi(g_link, g_watchdog); }

int main(int argc, char** argv) {
  if (firmware::reset_record::take() == firmware::reset_cause::watchdog) return second_boot();
  g_fed_phase = 0;
  std::uint32_t ticks = 0;
  std::uint32_t period_ms = 0;
  if (argc != 3 || !cortex_m::args::parse_u32(argv[1], ticks) || !cortex_m::args::parse_u32(argv[2], period_ms) ||
      ticks == 0 || period_ms == 0) {
    console::put("usage: watchdog_fed TICKS PERIOD_MS\n");
    return 2;
  }
  static firmware::cmsdk_uart uart{firmware::mps2_uart1, firmware::mps2_sysclk_hz, 9600};
  static firmware::systick_clock clock;
  g_link = &uart;
  firmware::systick_clock::start(firmware::mps2_sysclk_hz);
  g_watchdog.start(firmware::mps2_sysclk_hz, firmware::watchdog_timeout_ms);
  hal::millis next = clock.now_ms();
  for (std::uint32_t t = 0; t < ticks; ++t) {
    next += period_ms;
    while (!hal::reached(clock.now_ms(), next)) {
    }
    g_watchdog.feed();
  }
  if (g_watchdog.interrupt_raised()) {
    console::put("FAILED: the watchdog interrupt is raised after the fed phase\n");
    return 1;
  }
  console::line("watchdog_fed: fed ticks ", ticks);
  console::line("watchdog_fed: ms per tick ", period_ms);
  console::line("watchdog_fed: ms run ", clock.now_ms());
  console::put("watchdog_fed: now starving it\n");
  g_fed_phase = fed_phase_done;
  for (;;) {
  }
}
