#include <catch2/catch.hpp>

#include <cstdint>

#include "fakes/fake_hal.hpp"
#include "rprime/hal/robot_parts.hpp"

using namespace rprime;

namespace {

// A backend whose hooks (private, as in psos::robot, can::robot and
// sim::sim_hal) record what reached them and return what the test set.
class recording_robot final : public hal::robot_parts<recording_robot> {
 public:
  explicit recording_robot(const hal::clock& c) : clock_(&c) {}

  std::uint8_t channels = 5;
  hal::sonar_reading reading{};  // returned by every sonar read
  core::status sonar_reply = core::status::ok;
  hal::bump_state contact{};
  core::status motor_reply = core::status::ok;

  int sonar_reads = 0;
  std::uint8_t last_channel = 0xFF;
  int bump_reads = 0;
  int velocity_calls = 0;
  hal::velocity last_velocity{};
  int stop_calls = 0;

 private:
  friend struct hal::part_access;

  std::uint8_t sonar_channel_count() const { return channels; }
  core::result<hal::sonar_reading> sonar_read(std::uint8_t channel) {
    ++sonar_reads;
    last_channel = channel;
    if (sonar_reply != core::status::ok) return sonar_reply;
    return reading;
  }
  core::result<hal::bump_state> bump_read() {
    ++bump_reads;
    return contact;
  }
  core::status motor_set_velocity(hal::velocity cmd) {
    ++velocity_calls;
    last_velocity = cmd;
    return motor_reply;
  }
  core::status motor_stop() {
    ++stop_calls;
    return motor_reply;
  }
  const hal::clock& robot_clock() const { return *clock_; }

  hal::poll_result do_poll() override { return {}; }
  bool do_link_up() const override { return true; }
  core::status do_close(hal::millis) override { return motor_stop(); }

  const hal::clock* clock_;
};

}  // namespace

// The parts are bases holding only their vtable pointers: no pointer back
// to the owner per part (the Itanium/ARM C++ ABI of every rprime target).
static_assert(sizeof(hal::robot_parts<recording_robot>) == 4 * sizeof(void*));

TEST_CASE("robot_parts: each part's call reaches the owner's hook with its arguments", "[hal][robot_parts]") {
  fakes::manual_clock clk{1234};
  recording_robot bot{clk};
  hal::robot& r = bot;  // as the control loop sees it

  bot.reading = {870, true, 40};
  CHECK(r.sonar().channel_count() == 5);
  const core::result<hal::sonar_reading> s = r.sonar().read(3);
  REQUIRE(s.ok());
  CHECK(s.value().range_mm == 870);
  CHECK(s.value().valid);
  CHECK(s.value().age_ms == 40);
  CHECK(bot.sonar_reads == 1);
  CHECK(bot.last_channel == 3);

  bot.contact = {false, true};
  const core::result<hal::bump_state> b = r.bump().read();
  REQUIRE(b.ok());
  CHECK_FALSE(b.value().left);
  CHECK(b.value().right);
  CHECK(bot.bump_reads == 1);

  CHECK(r.motor().set_velocity({-150, 60}) == core::status::ok);
  CHECK(bot.velocity_calls == 1);
  CHECK(bot.last_velocity == hal::velocity{-150, 60});
  CHECK(r.motor().stop() == core::status::ok);
  CHECK(bot.stop_calls == 1);
  CHECK(bot.velocity_calls == 1);

  CHECK(&r.clock() == &clk);
  clk.advance(66);
  CHECK(r.clock().now_ms() == 1300);
}

TEST_CASE("robot_parts: a channel past the owner's count never reaches its hook", "[hal][robot_parts]") {
  fakes::manual_clock clk;
  recording_robot bot{clk};
  bot.channels = 7;
  const core::result<hal::sonar_reading> past = bot.sonar().read(7);
  REQUIRE_FALSE(past.ok());
  CHECK(past.error() == core::status::out_of_range);
  CHECK(bot.sonar_reads == 0);
  CHECK(bot.sonar().read(6).ok());
  CHECK(bot.last_channel == 6);
}

TEST_CASE("robot_parts: the hooks' failures come back unchanged", "[hal][robot_parts]") {
  fakes::manual_clock clk;
  recording_robot bot{clk};
  bot.sonar_reply = core::status::link_down;
  bot.motor_reply = core::status::would_block;
  const core::result<hal::sonar_reading> s = bot.sonar().read(0);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error() == core::status::link_down);
  CHECK(bot.motor().set_velocity({100, 0}) == core::status::would_block);
  CHECK(bot.motor().stop() == core::status::would_block);
  CHECK(bot.close() == core::status::would_block);
  CHECK(bot.stop_calls == 2);
}
