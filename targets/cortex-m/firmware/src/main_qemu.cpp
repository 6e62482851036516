// The firmware loop under test in QEMU: the same firmware::app as the board
// image, with the scripted PSOS robot as the UART stand-in and a lockstep
// clock (1 ms per idle main-loop pass), so the run is deterministic and
// fast. Flash is the NOR fake in the NORFAKE region; a slot image may be
// preloaded there (qemu -device loader,file=slot.bin,addr=0x21000000,
// force-raw=on), e.g. one written by tools/export-table.
//
//   rprime_firmware_qemu [SIPS] [expect-boot] [dump=HOSTFILE]
// Runs until the robot has sent SIPS SIPs (default 150), saving every 50
// steps, then checks that the loop behaved and exits 0, or prints each
// failed check and exits 1. With "expect-boot", booting from flash is one
// of the checks; dump=HOSTFILE writes the newest slot's policy image to a
// host file over semihosting (input for tools/export-table).
#include <cstdint>
#include <cstring>

#include "image.hpp"
#include "rprime/cortex_m/args.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/runtime.hpp"
#include "rprime/cortex_m/semihosting.hpp"
#include "rprime/firmware/scripted_robot.hpp"
#include "rprime/store/nor_flash.hpp"

namespace {

using namespace rprime;
namespace console = cortex_m::console;
using firmware::image::app_type;
using firmware::image::nor_sector;

class lockstep_clock final : public hal::clock {
 public:
  void advance(hal::millis ms) { now_ += ms; }

 private:
  hal::millis do_now_ms() const override { return now_; }
  hal::millis now_ = 0;
};

// Wraps the flash to check, at every erase, that the robot was told to stop.
class watched_flash final : public store::nor_flash {
 public:
  watched_flash(store::nor_flash& f, const firmware::scripted_robot& r) : f_(f), robot_(r) {}
  std::uint32_t erases = 0;
  std::uint32_t erases_while_moving = 0;

 private:
  std::size_t do_sector_size() const override { return f_.sector_size(); }
  std::size_t do_sector_count() const override { return f_.sector_count(); }
  core::status do_erase(std::size_t s) override {
    ++erases;
    if (robot_.commanded_v() != 0 || robot_.commanded_omega() != 0) ++erases_while_moving;
    return f_.erase(s);
  }
  core::status do_program(std::size_t o, const std::uint8_t* d, std::size_t n) override { return f_.program(o, d, n); }
  const std::uint8_t* do_map(std::size_t o) const override { return f_.map(o); }
  store::nor_flash& f_;
  const firmware::scripted_robot& robot_;
};

lockstep_clock g_clock;
firmware::scripted_robot g_robot{g_clock};
store::nor_flash_fake g_nor_flash{firmware::image::nor_base, nor_sector, firmware::image::nor_sectors};
watched_flash g_flash{g_nor_flash, g_robot};

int g_failures = 0;

void check(bool ok, const char* what) {
  if (ok) return;
  ++g_failures;
  console::put("FAILED: ");
  console::put(what);
  console::put("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t target_sips = 150;
  if (argc > 1) (void)cortex_m::args::parse_u32(argv[1], target_sips);  // not a number: the default
  bool expect_boot = false;
  const char* dump = nullptr;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "expect-boot") == 0) expect_boot = true;
    if (std::strncmp(argv[i], "dump=", 5) == 0) dump = argv[i] + 5;
  }
  firmware::app_config cfg;
  cfg.save_every_steps = 50;
  static app_type app{g_robot, g_clock, g_flash, cfg};

  console::put("firmware: learner ");
  console::put(app_type::learner_type::name);
  console::put("\n");
  check(app.boot() == core::status::ok, "boot: the two slots fit the flash");
  console::put(app.stats().boot_status == core::status::ok ? "firmware: booted from flash, generation "
                                                      : "firmware: no valid slot, zero table, generation ");
  console::put_u32(app.stats().boot_generation);
  console::put("\n");
  console::line("firmware: flash slot bytes ", static_cast<std::uint32_t>(nor_sector));
  if (expect_boot) check(app.stats().boot_status == core::status::ok, "booted from the preloaded slot");

  const std::uint32_t max_passes = target_sips * 200u + 5000u;
  std::uint32_t passes = 0;
  while (g_robot.stats().sips < target_sips && passes < max_passes) {
    if (!app.run_once()) g_clock.advance(1);
    ++passes;
  }
  // Final save, then a "reboot": the controller reloads the newest slot
  // (a second controller would not fit the 8 KiB RAM budget) and must come
  // back bit-identical.
  const auto final_gen = app.shut_down();
  const core::agent_counters learned = app.controller().counters();
  const std::uint32_t crc_saved = app.controller().table_crc();
  const auto rho_saved = app.controller().rho_raw();
  app.controller().reset();
  const bool wiped = app.controller().table_crc() != crc_saved;
  const auto reloaded = app.store().load(app.controller());
  if (dump != nullptr) {
    const auto slot = app.store().best();
    const std::uint8_t* image = slot.ok() ? firmware::image::nor_base + slot.value() * nor_sector : nullptr;
    check(image != nullptr &&
              cortex_m::semihosting::write_file(dump, image, app_type::store_type::image_bytes) == core::status::ok,
          "policy image dumped to the host");
  }

  const auto& st = app.stats();
  const auto& link = app.robot().link();
  const auto& lc = app.loop().counters();
  console::line("firmware: SIPs sent by the robot ", g_robot.stats().sips);
  console::line("firmware: SIPs decoded by the client ", link.stats().sips);
  console::line("firmware: controller steps ", st.steps);
  console::line("firmware: VEL commands ", g_robot.stats().vel_commands);
  console::line("firmware: stall SIPs ", g_robot.stats().stall_sips);
  console::line("firmware: bump steps ", learned.bumps);
  console::line("firmware: explorations ", learned.explorations);
  console::line("firmware: saves ", st.saves);
  console::line("firmware: erases ", g_flash.erases);
  console::line("firmware: newest generation ", st.last_generation);
  console::line("firmware: table updates ", learned.updates);
  console::put("firmware: table crc ");
  console::put_hex(crc_saved);
  console::put("\nfirmware: robot at x ");
  console::put_i32(g_robot.x_mm());
  console::put(" y ");
  console::put_i32(g_robot.y_mm());
  console::put(" heading ");
  console::put_i32(g_robot.heading_deg());
  console::put("\n");
  const std::size_t hw = cortex_m::stack_high_water();
  console::stack_line("firmware: stack high-water ");

  check(g_robot.stats().sips >= 100, "at least 100 SIP cycles ran");
  check(link.stats().connects == 1 && link.stats().link_losses == 0, "one connect, no link loss");
  check(link.rx_stats().rejected() == 0 && g_robot.rx_stats().rejected() == 0, "no malformed packets either way");
  check(link.stats().sip_rejects.total() == 0, "every SIP decoded");
  // One step per SIP: each decoded SIP after the first full sonar sweep ran a step.
  check(st.steps + 2 >= link.stats().sips && st.steps <= link.stats().sips, "one controller step per SIP");
  // The first SIP carries 4 of the 7 discs: its tick waits for the rest (unread).
  check(st.step_failures == 1 && lc.unread_ticks == 1 && lc.read_failures == 0,
        "no failed controller tick but the first SIP's");
  check(g_robot.stats().vel_commands >= st.steps, "every step commanded the motors");
  check(st.saves == st.steps / cfg.save_every_steps + 1 && st.failed_saves == 0, "periodic saves all verified");
  check(g_flash.erases == st.saves && g_flash.erases_while_moving == 0, "motors stopped before every erase");
  check(st.unflushed_stops == 0, "the stop was on the wire before each erase");
  check(g_nor_flash.bit_set_attempts() == 0, "flash programmed only after an erase");
  check(final_gen.ok() && reloaded.ok() && reloaded.value() == final_gen.value(), "reboot loads the newest slot");
  check(wiped && app.controller().table_crc() == crc_saved && app.controller().rho_raw() == rho_saved,
        "reloaded table is bit-identical");
  // Every step updates except the first and the one after each save.
  check(learned.updates + st.saves >= st.steps && learned.updates < st.steps && crc_saved != 0,
        "the table learned");
  check(hw < cortex_m::stack_size(), "stack within its reserve");
  console::put(g_failures == 0 ? "firmware: loop behaved\n" : "firmware: loop MISBEHAVED\n");
  return g_failures == 0 ? 0 : 1;
}
