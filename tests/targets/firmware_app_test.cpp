#include <catch2/catch.hpp>

#include <iterator>
#include <utility>
#include <vector>

#include "fakes/fake_hal.hpp"
#include "rprime/firmware/app.hpp"
#include "rprime/firmware/scripted_robot.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/parser.hpp"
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

// The robot's serial cable through a switch: while `cut`, neither end hears
// the other (the robot keeps running; its bytes and the app's are dropped).
class cuttable_wire final : public hal::byte_stream {
 public:
  explicit cuttable_wire(hal::byte_stream& robot) : robot_(robot) {}
  bool cut = false;  // the cable is pulled

 private:
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override {
    return cut ? core::result<std::size_t>{n} : robot_.write(data, n);
  }
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override {
    const core::result<std::size_t> r = robot_.read(buf, n);
    return cut && r.ok() ? core::result<std::size_t>{std::size_t{0}} : r;
  }
  hal::byte_stream& robot_;
};

}  // namespace

TEST_CASE("firmware app: one step per SIP, periodic verified saves, stop before erase", "[targets][firmware]") {
  rig r{std::vector<std::uint8_t>(2 * sector, 0xFF), 40};
  REQUIRE(r.app.boot() == core::status::ok);
  CHECK(r.app.stats().boot_status == core::status::not_found);
  r.run_sips(200);
  const auto& st = r.app.stats();
  CHECK(st.steps >= 198);
  CHECK(st.step_failures == 1);  // the first SIP carries 4 of the 7 discs: no step until all reported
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
    REQUIRE(r.app.boot() == core::status::ok);
    r.run_sips(100);
    REQUIRE(r.app.save_now().value() == 1);
    saved_crc = r.app.controller().table_crc();
    r.run_sips(160);  // learn more, then lose power half-way through the next save
    r.flash.cut_power_after(sector + 500);
    CHECK(r.app.save_now().error() == core::status::io_error);
    CHECK(r.app.stats().failed_saves == 1);
    CHECK(r.app.controller().table_crc() != saved_crc);
    flash_image = r.mem;
  }
  rig rebooted{flash_image, 0};
  REQUIRE(rebooted.app.boot() == core::status::ok);
  CHECK(rebooted.app.stats().boot_status == core::status::ok);
  CHECK(rebooted.app.stats().boot_generation == 1);
  CHECK(rebooted.app.controller().table_crc() == saved_crc);
  rebooted.run_sips(60);
  CHECK(rebooted.app.save_now().value() == 2);  // into the slot the cut left half-written
}

TEST_CASE("roaming firmware app: the recommended learner steps, saves into its slots and boots its table",
          "[targets][firmware]") {
  using app_t = firmware::roaming_app;
  STATIC_REQUIRE(app_t::slot_bytes == 3328);
  STATIC_REQUIRE(app_t::store_type::image_bytes <= app_t::slot_bytes);
  STATIC_REQUIRE(firmware::app::slot_bytes == 1280);
  constexpr std::size_t slot = app_t::slot_bytes;
  std::vector<std::uint8_t> mem(2 * slot, 0xFF);
  fakes::manual_clock clock;
  std::uint32_t saved_crc = 0;
  {
    firmware::scripted_robot robot{clock};
    store::nor_flash_fake flash{mem.data(), slot, 2};
    firmware::app_config cfg;
    cfg.save_every_steps = 50;
    app_t app{robot, clock, flash, cfg};
    CHECK(app.controller().config() == core::roaming_config());
    REQUIRE(app.boot() == core::status::ok);
    CHECK(app.stats().boot_status == core::status::not_found);
    for (int guard = 0; robot.stats().sips < 160 && guard < 500000; ++guard) {
      if (!app.run_once()) clock.advance(1);
    }
    CHECK(app.stats().steps >= 158);
    CHECK(app.stats().saves == app.stats().steps / 50);
    CHECK(app.stats().failed_saves == 0);
    CHECK(app.stats().unflushed_stops == 0);
    CHECK(app.controller().counters().updates > 100);
    REQUIRE(app.save_now().ok());
    saved_crc = app.controller().table_crc();
  }
  // Its image is the 195-state encoder's: the paper app refuses it...
  {
    std::vector<std::uint8_t> copy = mem;
    firmware::scripted_robot robot{clock};
    store::nor_flash_fake flash{copy.data(), slot, 2};
    firmware::app paper{robot, clock, flash};
    REQUIRE(paper.boot() == core::status::ok);
    CHECK(paper.stats().boot_status == core::status::not_found);  // neither slot holds a 65-state image
    CHECK(paper.store().inspect(0).check == core::status::mismatch);
  }
  // ...and a roaming app boots it bit for bit.
  firmware::scripted_robot robot{clock};
  store::nor_flash_fake flash{mem.data(), slot, 2};
  app_t rebooted{robot, clock, flash};
  REQUIRE(rebooted.boot() == core::status::ok);
  CHECK(rebooted.stats().boot_status == core::status::ok);
  CHECK(rebooted.controller().table_crc() == saved_crc);
}

TEST_CASE("firmware app: shut_down saves with the motors stopped, then closes the robot", "[targets][firmware]") {
  rig r{std::vector<std::uint8_t>(2 * sector, 0xFF), 0};
  REQUIRE(r.app.boot() == core::status::ok);
  r.run_sips(80);
  REQUIRE(r.robot.open());
  const auto g = r.app.shut_down();
  REQUIRE(g.ok());
  CHECK(g.value() == 1);
  CHECK(r.app.stats().stops_before_erase == 1);
  CHECK(r.app.robot().link().tx_pending() == 0);
  CHECK_FALSE(r.robot.open());  // CLOSE arrived (the robot parses what is written to it)
  CHECK(r.robot.commanded_v() == 0);
  CHECK(r.robot.commanded_omega() == 0);
}

TEST_CASE("firmware app: a link outage ends the episode, so no update spans it", "[targets][firmware]") {
  fakes::manual_clock clock;
  firmware::scripted_robot robot{clock};
  cuttable_wire wire{robot};
  std::vector<std::uint8_t> mem(2 * sector, 0xFF);
  store::nor_flash_fake flash{mem.data(), sector, 2};
  firmware::app app{wire, clock, flash, rig::config(0)};
  REQUIRE(app.boot() == core::status::ok);
  auto run_until_steps = [&](std::uint32_t steps) {
    for (int guard = 0; app.stats().steps < steps && guard < 500000; ++guard) {
      if (!app.run_once()) clock.advance(1);
    }
    REQUIRE(app.stats().steps == steps);
  };
  run_until_steps(50);
  const std::uint32_t updates = app.controller().counters().updates;
  REQUIRE(updates == 49);  // every step but the first updated the previous (s, a)

  wire.cut = true;  // 1.5 s without SIPs: the client declares the link lost
  for (int ms = 0; ms < 1500; ++ms) {
    (void)app.run_once();
    clock.advance(1);
  }
  wire.cut = false;
  REQUIRE(app.robot().link().stats().link_losses == 1);
  CHECK(app.stats().steps == 50);
  CHECK_FALSE(app.loop().driving());

  run_until_steps(51);  // the first step after the reconnect
  CHECK(app.robot().link().stats().connects == 2);
  CHECK(app.controller().counters().updates == updates);  // nothing learned across the outage
  run_until_steps(52);
  CHECK(app.controller().counters().updates == updates + 1);
  CHECK(app.loop().driving());
}

namespace {
// The packets a PSOS parser finds in `bytes`.
std::vector<std::pair<std::uint8_t, std::int32_t>> commands_in(const std::vector<std::uint8_t>& bytes) {
  psos::parser p;
  std::vector<std::pair<std::uint8_t, std::int32_t>> out;
  auto take = [&] { out.emplace_back(p.packet().type, psos::decode_int_arg(p.packet()).value_or(-1)); };
  for (const std::uint8_t b : bytes) {
    if (p.feed(b)) take();
    while (p.next()) take();
  }
  return out;
}
}  // namespace

TEST_CASE("firmware panic stop: every byte of VEL 0 + RVEL 0 reaches a one-byte UART", "[targets][firmware]") {
  const psos::frame vel0 = psos::vel(0);
  const psos::frame rvel0 = psos::rvel(0);
  std::vector<std::uint8_t> expected(vel0.data(), vel0.data() + vel0.size());
  expected.insert(expected.end(), rvel0.data(), rvel0.data() + rvel0.size());
  CHECK(std::vector<std::uint8_t>(std::begin(firmware::panic_stop_frames), std::end(firmware::panic_stop_frames)) ==
        expected);

  fakes::fake_byte_stream uart;
  uart.write_capacity = 1;  // the CMSDK UART's holding register
  // A VEL 250 the client had half written when the panic came.
  const psos::frame moving = psos::vel(250);
  uart.sent.assign(moving.data(), moving.data() + 4);
  REQUIRE(firmware::send_panic_stop(uart) == core::status::ok);
  const auto got = commands_in(uart.sent);
  using cmd = std::pair<std::uint8_t, std::int32_t>;
  const cmd stop_v{static_cast<std::uint8_t>(psos::command::vel), 0};
  const cmd stop_w{static_cast<std::uint8_t>(psos::command::rvel), 0};
  REQUIRE(got.size() >= 2);
  CHECK(got[got.size() - 2] == stop_v);
  CHECK(got.back() == stop_w);
  CHECK(uart.sent.size() == 4 + 2 * sizeof firmware::panic_stop_frames);
}

TEST_CASE("firmware panic stop: a stuck transmitter times out, a dead one reports", "[targets][firmware]") {
  fakes::fake_byte_stream uart;
  uart.write_capacity = 0;
  CHECK(firmware::send_panic_stop(uart, 100) == core::status::timeout);
  uart.closed = true;
  CHECK(firmware::send_panic_stop(uart) == core::status::link_down);
}
