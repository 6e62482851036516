#include <catch2/catch.hpp>

#include <vector>

#include "fakes/fake_hal.hpp"
#include "rprime/firmware/app.hpp"
#include "rprime/firmware/scripted_robot.hpp"
#include "rprime/store/nor_flash.hpp"

using namespace rprime;

namespace {

constexpr std::size_t sector = 2048;

struct rig {
  fakes::manual_clock clock;
  firmware::scripted_robot robot{clock};
  std::vector<std::uint8_t> mem;
  store::nor_flash_fake flash;
  firmware::app app;

  explicit rig(std::vector<std::uint8_t> image, std::uint32_t save_every)
      : mem(std::move(image)), flash(mem.data(), sector, 2), app(robot, clock, flash, config(save_every)) {}
  static firmware::app_config config(std::uint32_t save_every) {
    firmware::app_config c;
    c.save_every_steps = save_every;
    return c;
  }
  void run_sips(std::uint32_t sips) {
    for (int guard = 0; robot.stats().sips < sips && guard < 500000; ++guard) {
      if (!app.run_once()) clock.advance(1);
    }
  }
};

}  // namespace

TEST_CASE("firmware app: one step per SIP, periodic verified saves, stop before erase", "[targets][firmware]") {
  rig r{std::vector<std::uint8_t>(2 * sector, 0xFF), 40};
  REQUIRE(r.app.boot() == status::ok);
  CHECK(r.app.stats().boot_status == status::not_found);
  r.run_sips(200);
  const auto& st = r.app.stats();
  CHECK(st.steps >= 198);
  CHECK(st.step_failures == 0);
  CHECK(st.saves == st.steps / 40);
  CHECK(st.failed_saves == 0);
  CHECK(st.stops_before_erase == st.saves);
  CHECK(st.unflushed_stops == 0);
  CHECK(r.flash.erases() == st.saves);
  CHECK(r.flash.bit_set_attempts() == 0);
  CHECK(r.app.robot().link().rx_stats().rejected() == 0);
}

TEST_CASE("firmware app: boots the newest slot, and a power cut mid-save keeps the previous table",
          "[targets][firmware]") {
  std::vector<std::uint8_t> flash_image;
  std::uint32_t saved_crc = 0;
  {
    rig r{std::vector<std::uint8_t>(2 * sector, 0xFF), 0};
    REQUIRE(r.app.boot() == status::ok);
    r.run_sips(100);
    REQUIRE(r.app.save_now().value() == 1);
    saved_crc = r.app.controller().table_crc();
    r.run_sips(160);  // learn more, then lose power half-way through the next save
    r.flash.cut_power_after(sector + 500);
    CHECK(r.app.save_now().error() == status::io_error);
    CHECK(r.app.stats().failed_saves == 1);
    CHECK(r.app.controller().table_crc() != saved_crc);
    flash_image = r.mem;
  }
  rig rebooted{flash_image, 0};
  REQUIRE(rebooted.app.boot() == status::ok);
  CHECK(rebooted.app.stats().boot_status == status::ok);
  CHECK(rebooted.app.stats().boot_generation == 1);
  CHECK(rebooted.app.controller().table_crc() == saved_crc);
  rebooted.run_sips(60);
  CHECK(rebooted.app.save_now().value() == 2);  // into the slot the cut left half-written
}
