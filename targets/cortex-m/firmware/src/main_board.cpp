// The firmware image for a board on the Pioneer's serial port: UART0 at
// 9600 8N1, milliseconds from a free-running timer (timer_clock), the R' loop forever, fed to the MPS2
// watchdog once per completed pass (watchdog_timeout_ms: a pass that does
// not return in time gets the NMI's motor stop, then a reset). Flash: under
// QEMU the NOR fake in the NORFAKE region (PSRAM at 0x21000000, which
// targets/cortex-m/run-board --flash backs with a file) stands in for the
// part's flash (a driver for a real part implements store::nor_flash the
// same way). Against the simulator: targets/cortex-m/run-board (docs/TARGETS.md).
//
// The console (semihosting: QEMU's stdout, or a debugger's) gets one line
// per event: boot, connect, link loss, save, and every `report` steps.
// Command line (semihosting only; a board without a debugger has none and
// runs forever):
//   seconds=N  after N s of SysTick time: save (the motors stopped first),
//              CLOSE, print the totals, exit 0 if the run was clean
//              (no failed save, no malformed packet, no unflushed stop,
//              the stack inside its reserve, at least one step), else 1
//   steps=N    the same end after N controller steps
//   report=N   a progress line every N controller steps (default 100; 0: none)
//   seed=N     the agent's random seed (exploration; default 1), e.g. to
//              compare with `rprime run --learn` on the same SIPs
//   save=N     save the table every N controller steps (default 600; 0:
//              only at the end)
#include <cstdint>

#include "image.hpp"
#include "rprime/cortex_m/args.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/runtime.hpp"
#include "rprime/firmware/board.hpp"
#include "rprime/store/nor_flash.hpp"

namespace {

using namespace rprime;
namespace console = cortex_m::console;
using firmware::image::app_type;

constexpr firmware::cmsdk_watchdog g_watchdog{firmware::mps2_watchdog};

firmware::cmsdk_uart* g_uart_for_panic = nullptr;

void put_crc(const char* label, std::uint32_t crc) {
  console::put(label);
  console::put_hex(crc);
}

// Prints the link's and the loop's totals.
void report_totals(app_type& a, const firmware::cmsdk_uart& uart) {
  const auto& st = a.stats();
  const auto& ls = a.robot().link().stats();
  console::line("rprime: steps ", st.steps);
  console::line("rprime: SIPs without a step ", st.step_failures);
  const auto& lc = a.loop().counters();
  console::line("rprime:   of which unread discs ", lc.unread_ticks);
  console::line("rprime:   of which stale readings ", lc.stale_ticks);
  console::line("rprime:   of which silent sonar ", lc.silent_ticks);
  console::line("rprime: saves ", st.saves);
  console::line("rprime: failed saves ", st.failed_saves);
  console::line("rprime: newest generation ", st.last_generation);
  console::line("rprime: connects ", ls.connects);
  console::line("rprime: link losses ", ls.link_losses);
  console::line("rprime: SIPs ", ls.sips);
  console::line("rprime: rx rejected packets ", a.robot().link().rx_stats().rejected() + ls.sip_rejects.total());
  console::line("rprime: uart overruns ", uart.rx_overruns());
  console::line("rprime: unflushed stops ", st.unflushed_stops);
  console::line("rprime: bumps ", a.controller().counters().bumps);
  put_crc("rprime: table crc ", a.controller().table_crc());
  console::put("\n");
  console::stack_line("rprime: stack high-water ");
}

// The timed end (seconds=N): save, close, report. Returns: the exit status.
int finish(app_type& a, const firmware::cmsdk_uart& uart) {
  const auto saved = a.shut_down();  // stops the motors and flushes first, then CLOSE
  if (saved.ok()) {
    console::put("rprime: saved generation ");
    console::put_u32(saved.value());
    put_crc(", table crc ", a.controller().table_crc());
    console::put("\n");
  }
  report_totals(a, uart);
  const auto& st = a.stats();
  const bool clean = st.steps > 0 && st.failed_saves == 0 && st.unflushed_stops == 0 &&
                     a.robot().link().rx_stats().rejected() == 0 && a.robot().link().stats().sip_rejects.total() == 0 &&
                     a.robot().link().tx_pending() == 0 && cortex_m::stack_high_water() < cortex_m::stack_size();
  console::put(clean ? "rprime: ran cleanly\n" : "rprime: run NOT clean\n");
  return clean ? 0 : 1;
}

}  // namespace

// Best effort: a PSOS VEL 0 + RVEL 0 straight to the UART, every byte;
// then, with no debugger attached, a reset (the semihosting report would
// park the core).
extern "C" void rprime_target_on_panic() { firmware::stop_then_reset_unless_debugged(g_uart_for_panic); }

// A CPU fault stops the motors (and resets) the same way.
extern "C" void rprime_target_on_fault() { rprime_target_on_panic(); }

// The watchdog's first expiry: stop the motors, then its second expiry resets.
extern "C" void rprime_nmi_handler() { firmware::on_watchdog_nmi(g_uart_for_panic, g_watchdog); }

int main(int argc, char** argv) {
  std::uint32_t seconds = 0;
  std::uint32_t max_steps = 0;
  std::uint32_t report_every = 100;
  std::uint32_t seed = 0;
  bool seeded = false;
  firmware::app_config cfg;
  for (int i = 1; i < argc; ++i) {
    if (cortex_m::args::parse_key_u32(argv[i], "seed", seed)) {
      seeded = true;
    } else if (!cortex_m::args::parse_key_u32(argv[i], "seconds", seconds) &&
               !cortex_m::args::parse_key_u32(argv[i], "steps", max_steps) &&
               !cortex_m::args::parse_key_u32(argv[i], "report", report_every) &&
               !cortex_m::args::parse_key_u32(argv[i], "save", cfg.save_every_steps)) {
      console::put("rprime: unknown argument (want seconds=N steps=N report=N seed=N save=N): ");
      console::put(argv[i]);
      console::put("\n");
      return 2;
    }
  }
  static firmware::cmsdk_uart uart{firmware::mps2_uart0, firmware::mps2_sysclk_hz, 9600};
  static firmware::timer_clock clock{firmware::mps2_timer0, firmware::mps2_sysclk_hz};
  static store::nor_flash_fake flash{firmware::image::nor_base, firmware::image::nor_sector,
                                     firmware::image::nor_sectors};
  static app_type app{uart, clock, flash, cfg};
  g_uart_for_panic = &uart;
  const firmware::reset_cause cause = firmware::reset_record::take();
  g_watchdog.start(firmware::mps2_sysclk_hz, firmware::watchdog_timeout_ms);
  clock.start();
  firmware::systick_clock::start(firmware::mps2_sysclk_hz);  // wakes sleep_until_rx() every ms
  if (cause == firmware::reset_cause::watchdog) {
    console::line("rprime: reset by the watchdog; watchdog resets since power-up ",
                  firmware::reset_record::watchdog_resets());
  }
  if (cause == firmware::reset_cause::panic) console::put("rprime: reset after a panic or fault\n");
  if (seeded) {
    core::agent_config c = app.controller().config();
    c.seed = seed;
    if (app.controller().configure(c) != core::status::ok) core::panic("agent seed refused");
  }
  console::put("rprime: learner ");
  console::put(app_type::learner_type::name);
  console::put("\n");
  if (app.boot() != core::status::ok) core::panic("flash slots do not fit the device");
  console::put(app.stats().boot_status == core::status::ok ? "rprime: table from flash, generation "
                                                      : "rprime: no valid slot, zero table, generation ");
  console::put_u32(app.stats().boot_generation);
  put_crc(", table crc ", app.controller().table_crc());
  console::put("\n");

  std::uint32_t connects = 0;
  std::uint32_t losses = 0;
  std::uint32_t saves = 0;
  for (;;) {
    const bool stepped = app.run_once();
    g_watchdog.feed();
    if (!stepped && app.robot().link().tx_pending() == 0) uart.sleep_until_rx(firmware::mps2_uart0_rx_irq);
    const auto& ls = app.robot().link().stats();
    if (ls.connects != connects) {
      connects = ls.connects;
      console::put("rprime: connected to ");
      console::put(app.robot().link().robot_name());
      console::put(" (");
      console::put(app.robot().link().robot_subclass());
      console::put("), connect ");
      console::put_u32(connects);
      console::line(", at ms ", clock.now_ms());
    }
    if (ls.link_losses != losses) {
      losses = ls.link_losses;
      console::line("rprime: link lost, motors stopped; reconnecting; steps so far ", app.stats().steps);
    }
    if (app.stats().saves != saves) {
      saves = app.stats().saves;
      console::put("rprime: saved generation ");
      console::put_u32(app.stats().last_generation);
      console::put(" at step ");
      console::put_u32(app.stats().steps);
      put_crc(", table crc ", app.controller().table_crc());
      console::put("\n");
    }
    if (stepped && report_every != 0 && app.stats().steps % report_every == 0) {
      console::put("rprime: step ");
      console::put_u32(app.stats().steps);
      console::put(", bumps ");
      console::put_u32(app.controller().counters().bumps);
      console::put(", explorations ");
      console::put_u32(app.controller().counters().explorations);
      console::put(", SIPs ");
      console::put_u32(ls.sips);
      put_crc(", table crc ", app.controller().table_crc());
      console::put("\n");
    }
    if ((seconds != 0 && clock.now_ms() >= seconds * 1000u) || (max_steps != 0 && app.stats().steps >= max_steps)) {
      return finish(app, uart);
    }
  }
}
