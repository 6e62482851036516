// The controller's CAN backend on a fake port and a manual clock: sensor
// sets, motor frames, the heartbeat, link supervision, and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <deque>
#include <utility>

#include "can_test_util.hpp"
#include "fakes/fake_hal.hpp"
#include "rprime/can/robot.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

struct rig {
  fakes::manual_clock clock{1000};
  fakes::fake_can_port port;
  can::robot link{port, clock};

  void deliver(std::uint8_t cycle) {
    for (const auto& f : test::cycle_frames(cycle)) port.incoming.push_back(f);
  }
  void deliver(const test::cycle_data& c) {
    for (const auto& f : test::cycle_frames(c)) port.incoming.push_back(f);
  }
  std::vector<message> sent(kind k) const {
    std::vector<message> out;
    for (const auto& f : port.sent) {
      const auto d = decode(f);
      REQUIRE(d.ok());
      if (d.value().k == k) out.push_back(d.value());
    }
    return out;
  }
  std::vector<message> motor_frames() const { return sent(kind::motor_cmd); }
  std::vector<message> stop_frames() const { return sent(kind::stop); }
};

}  // namespace

TEST_CASE("before any sensor set the link is down and nothing drives") {
  rig r;
  CHECK(r.link.receive() == core::status::ok);
  CHECK_FALSE(r.link.link_up());
  CHECK(r.link.sonar().read(0).error() == core::status::link_down);
  CHECK(r.link.bump().read().error() == core::status::link_down);
  CHECK(r.link.motor().set_velocity({250, 0}) == core::status::link_down);
  CHECK(r.motor_frames().empty());
  CHECK(r.link.sonar().channel_count() == 7);
  CHECK(r.link.sonar().read(7).error() == core::status::out_of_range);
}

TEST_CASE("a complete set brings the link up with its readings and their age") {
  rig r;
  test::cycle_data c;
  c.cycle = 3;
  c.valid_mask = 0b1110111;
  c.bump_left = true;
  r.deliver(c);
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK(r.link.link_up());
  CHECK(r.link.stats().sensor_sets == 1);
  CHECK(r.link.stats().link_ups == 1);
  r.clock.advance(40);
  for (std::uint8_t ch = 0; ch < 7; ++ch) {
    const auto s = r.link.sonar().read(ch);
    REQUIRE(s.ok());
    CHECK(s.value().range_mm == c.range_mm[ch]);
    CHECK(s.value().valid == (ch != 3));
    CHECK(s.value().age_ms == 40);
  }
  const auto b = r.link.bump().read();
  REQUIRE(b.ok());
  CHECK(b.value().left);
  CHECK_FALSE(b.value().right);
}

TEST_CASE("set_velocity() sends a clamped velocity motor_cmd answering the latest cycle") {
  rig r;
  r.deliver(17);
  REQUIRE(r.link.receive() == core::status::ok);
  REQUIRE(r.link.motor().set_velocity({0, 60}) == core::status::ok);
  REQUIRE(r.link.motor().set_velocity({900, -250}) == core::status::ok);  // beyond Pioneer 1 limits
  const auto m = r.motor_frames();
  REQUIRE(m.size() == 2);
  CHECK(m[0].motor.mode == motor_mode::velocity);
  CHECK(m[0].motor.v_mm_s == 0);
  CHECK(m[0].motor.omega_cdeg_s == 6000);  // 60 deg/s
  CHECK(m[0].motor.cycle == 17);
  CHECK(m[1].motor.v_mm_s == 400);
  CHECK(m[1].motor.omega_cdeg_s == -10000);
  REQUIRE(r.link.send_action(core::action::backward) == core::status::ok);
  const auto a = r.motor_frames();
  REQUIRE(a.size() == 3);
  CHECK(a[2].motor.mode == motor_mode::action);
  CHECK(a[2].motor.action == 3);
  CHECK(r.link.stats().motor_frames == 3);
}

TEST_CASE("no sensor set for 300 ms: link down, stop and zero velocity sent once") {
  rig r;
  r.deliver(1);
  REQUIRE(r.link.receive() == core::status::ok);
  r.clock.advance(299);
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK(r.link.link_up());
  CHECK(r.stop_frames().empty());
  r.clock.advance(1);
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK_FALSE(r.link.link_up());
  CHECK(r.link.stats().link_losses == 1);
  const auto stops = r.stop_frames();
  REQUIRE(stops.size() == 1);
  CHECK(stops[0].stop.reason == stop_reason::link_lost);
  const auto m = r.motor_frames();
  REQUIRE(m.size() == 1);
  CHECK(m[0].motor.v_mm_s == 0);
  CHECK(m[0].motor.omega_cdeg_s == 0);
  // Reads now fail and driving sends nothing.
  CHECK(r.link.sonar().read(0).error() == core::status::link_down);
  CHECK(r.link.bump().read().error() == core::status::link_down);
  CHECK(r.link.motor().set_velocity({250, 0}) == core::status::link_down);
  r.clock.advance(500);
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK(r.stop_frames().size() == 1);
  CHECK(r.motor_frames().size() == 1);
  // motor.stop() is always attempted.
  CHECK(r.link.motor().stop() == core::status::ok);
  CHECK(r.stop_frames().size() == 2);
  // The robot comes back (it may have restarted: an older cycle is fine),
  // but only its third advancing set brings the link up.
  for (std::uint8_t c = 0; c < 3; ++c) {
    r.clock.advance(100);
    r.deliver(c);
    REQUIRE(r.link.receive() == core::status::ok);
    CHECK(r.link.link_up() == (c == 2));
  }
  CHECK(r.link.stats().link_ups == 2);
  CHECK(r.link.motor().set_velocity({250, 0}) == core::status::ok);
}

TEST_CASE("after a link loss, a robot re-sending one old set never drives again") {
  rig r;
  for (std::uint8_t c = 160; c <= 163; ++c) {
    r.deliver(c);
    REQUIRE(r.link.receive() == core::status::ok);
    r.clock.advance(100);
  }
  REQUIRE(r.link.link_up());
  const std::size_t before = r.motor_frames().size();
  for (int loss = 0; loss < 4; ++loss) {
    r.clock.advance(300);  // silent: the link is lost
    REQUIRE(r.link.receive() == core::status::ok);
    CHECK_FALSE(r.link.link_up());
    for (int k = 0; k < 5; ++k) {  // then the same cycle 163, again and again
      r.deliver(163);
      REQUIRE(r.link.receive() == core::status::ok);
      CHECK_FALSE(r.link.link_up());
      CHECK(r.link.motor().set_velocity({250, 0}) == core::status::link_down);
      r.clock.advance(50);
    }
  }
  CHECK(r.link.stats().link_losses >= 1);
  CHECK(r.link.stats().link_ups == 1);
  const auto m = r.motor_frames();
  for (std::size_t i = before; i < m.size(); ++i) CHECK(m[i].motor.v_mm_s == 0);  // only the loss's zero command
}

TEST_CASE("after a link loss, a frame from a future cycle neither blinds the link nor reaches the motors") {
  rig r;
  for (std::uint8_t c = 1; c <= 5; ++c) {
    r.deliver(c);
    REQUIRE(r.link.receive() == core::status::ok);
    r.clock.advance(100);
  }
  r.clock.advance(300);
  REQUIRE(r.link.receive() == core::status::ok);
  REQUIRE_FALSE(r.link.link_up());
  test::cycle_data ghost;
  ghost.cycle = 5 + 30;
  ghost.range_mm = {1111, 2222, 3333, 3000, 3000, 3000, 3000};
  r.port.incoming.push_back(test::cycle_frames(ghost)[0]);
  REQUIRE(r.link.receive() == core::status::ok);
  int up_after = -1;
  for (std::uint8_t c = 6; c < 6 + 35; ++c) {
    r.clock.advance(100);
    r.deliver(c);
    REQUIRE(r.link.receive() == core::status::ok);
    if (r.link.link_up() && up_after < 0) up_after = c - 5;
    if (r.link.link_up()) {
      CHECK(r.link.sonar().read(0).value().range_mm == 1000);
      CHECK(r.link.sensors().cycle == c);
    }
  }
  CHECK(up_after == 3);  // the third fresh set, not 29 sets later
  CHECK(r.link.stats().rx.stale == 0);
}

TEST_CASE("sonar readings outside the sensor's 200..5000 mm are bad values: the frame is dropped") {
  rig r;
  for (std::uint16_t mm : {0, 199, 5001, 65535}) {
    test::cycle_data c;
    c.cycle = 1;
    c.range_mm.fill(mm);
    std::vector<hal::can_frame> frames;
    for (std::uint8_t part = 0; part < sonar_frame_count; ++part) {  // hand-packed: the encoder refuses them
      hal::can_frame f{};
      f.id = static_cast<std::uint32_t>(id::sonar_a + part);
      f.dlc = part < 2 ? 8 : 4;
      f.data[0] = 1;
      f.data[1] = part < 2 ? 0x07 : 0x01;
      for (int i = 0; i < (part < 2 ? 3 : 1); ++i) {
        f.data[2 + 2 * i] = static_cast<std::uint8_t>(mm & 0xFF);
        f.data[3 + 2 * i] = static_cast<std::uint8_t>(mm >> 8);
      }
      CHECK(decode(f).error() == core::status::out_of_range);
      frames.push_back(f);
    }
    const std::uint32_t bad = r.link.stats().rx.bad_value;
    for (const auto& f : frames) r.port.incoming.push_back(f);
    r.port.incoming.push_back(test::cycle_frames(1)[3]);  // its bump frame
    REQUIRE(r.link.receive() == core::status::ok);
    CHECK(r.link.stats().rx.bad_value == bad + 3);
    CHECK_FALSE(r.link.link_up());
    CHECK(r.link.stats().sensor_sets == 0);
  }
  // A disc without an echo carries no range: 0 there is fine.
  test::cycle_data quiet;
  quiet.cycle = 2;
  quiet.range_mm.fill(0);
  quiet.valid_mask = 0;
  r.deliver(quiet);
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK(r.link.link_up());
  CHECK_FALSE(r.link.sonar().read(3).value().valid);
}

TEST_CASE("supervision runs in the HAL reads too, without a poll") {
  rig r;
  r.deliver(1);
  REQUIRE(r.link.receive() == core::status::ok);
  r.clock.advance(300);
  CHECK(r.link.sonar().read(2).error() == core::status::link_down);
  CHECK(r.stop_frames().size() == 1);
}

TEST_CASE("frames that keep arriving but never complete a set do not keep the link up") {
  rig r;
  r.deliver(1);
  REQUIRE(r.link.receive() == core::status::ok);
  for (std::uint8_t c = 2; c < 10; ++c) {
    r.clock.advance(100);
    auto frames = test::cycle_frames(c);
    frames.erase(frames.begin() + 1);  // sonar_b lost every cycle
    for (const auto& f : frames) r.port.incoming.push_back(f);
    REQUIRE(r.link.receive() == core::status::ok);
  }
  CHECK_FALSE(r.link.link_up());
  CHECK(r.link.stats().link_losses == 1);
  CHECK(r.link.stats().rx.incomplete >= 5);
}

TEST_CASE("replayed old cycles do not keep the link up") {
  rig r;
  r.deliver(50);
  REQUIRE(r.link.receive() == core::status::ok);
  for (int k = 0; k < 3; ++k) {
    r.clock.advance(100);
    r.deliver(50);
    REQUIRE(r.link.receive() == core::status::ok);
  }
  CHECK_FALSE(r.link.link_up());
  CHECK(r.link.stats().rx.stale == 12);  // 4 frames x 3 replays
}

TEST_CASE("malformed, unknown and error frames are counted and dropped") {
  rig r;
  r.deliver(1);
  REQUIRE(r.link.receive() == core::status::ok);
  const hal::millis before = r.link.sensors_ms();
  hal::can_frame f = test::cycle_frames(2)[0];
  f.dlc = 5;
  r.port.incoming.push_back(f);            // wrong DLC
  hal::can_frame u;
  u.id = 0x123;
  u.dlc = 8;
  r.port.incoming.push_back(u);            // unknown id
  hal::can_frame e;
  e.error = true;
  e.id = error_class::bus_off;
  e.dlc = 8;
  r.port.incoming.push_back(e);            // bus-off error frame
  hal::can_frame bad = test::cycle_frames(2)[3];
  bad.data[1] = 0xF0;                      // undefined bump bits
  r.port.incoming.push_back(bad);
  r.port.incoming.push_back(encode(velocity_command(100, 0, 0)).value());  // a controller frame
  r.clock.advance(10);
  REQUIRE(r.link.receive() == core::status::ok);
  const auto& rx = r.link.stats().rx;
  CHECK(rx.frames == 9);
  CHECK(rx.wrong_dlc == 1);
  CHECK(rx.unknown_id == 2);
  CHECK(rx.bad_value == 1);
  CHECK(rx.error_frames == 1);
  CHECK(rx.bus_off == 1);
  CHECK(r.link.sensors_ms() == before);
  CHECK(r.link.sensors().cycle == 1);
  CHECK(r.motor_frames().empty());
  CHECK(r.link.link_up());
}

TEST_CASE("the heartbeat goes out every 100 ms with the error counters") {
  rig r;
  REQUIRE(r.link.receive() == core::status::ok);  // first one at start
  hal::can_frame junk;
  junk.id = 0x7F0;
  r.port.incoming.push_back(junk);
  for (int k = 0; k < 10; ++k) {
    r.clock.advance(50);
    REQUIRE(r.link.receive() == core::status::ok);
  }
  const auto hb = r.sent(kind::controller_status);
  REQUIRE(hb.size() == 6);  // t = 0, 100, ..., 500
  CHECK(hb[0].status.seq == 0);
  CHECK(hb[5].status.seq == 5);
  CHECK(hb[5].status.state == static_cast<std::uint8_t>(controller_state::link_down));
  CHECK(hb[5].status.rx_errors == 1);
  CHECK(r.link.stats().status_frames == 6);
}

TEST_CASE("the robot's heartbeat is recorded") {
  rig r;
  status_msg s{9, static_cast<std::uint8_t>(robot_state::watchdog_stop), 3, 4, 5};
  r.port.incoming.push_back(encode_robot_status(s).value());
  REQUIRE(r.link.receive() == core::status::ok);
  CHECK(r.link.stats().robot_status == 1);
  CHECK(r.link.robot_status().seq == 9);
  CHECK(r.link.robot_status().events == 5);
}

TEST_CASE("port errors are reported and supervision still runs") {
  rig r;
  r.deliver(1);
  REQUIRE(r.link.receive() == core::status::ok);
  r.port.poll_reply = core::status::bus_error;
  r.clock.advance(300);
  CHECK(r.link.receive() == core::status::bus_error);
  CHECK(r.link.stats().port_errors == 1);
  CHECK(r.link.stats().last_port_error == core::status::bus_error);
  CHECK_FALSE(r.link.link_up());
  // The stop could not be sent either: counted, no crash.
  r.port.poll_reply = core::status::ok;
  r.port.send_reply = core::status::bus_error;
  CHECK(r.link.motor().stop() == core::status::bus_error);
  CHECK(r.link.stats().tx_failures >= 1);
}

TEST_CASE("wait_sensors returns each new set once, and times out without one") {
  rig r;
  CHECK(r.link.wait_sensors(100).error() == core::status::link_down);
  r.deliver(4);
  const auto c = r.link.wait_sensors(100);
  REQUIRE(c.ok());
  CHECK(c.value() == 4);
  CHECK(r.link.wait_sensors(100).error() == core::status::timeout);
  r.deliver(5);
  CHECK(r.link.wait_sensors(0).value() == 5);
  r.port.poll_reply = core::status::io_error;
  CHECK(r.link.wait_sensors(100).error() == core::status::io_error);
}

namespace {

// A port on the manual clock that really waits: poll(timeout) advances the
// clock to the next scheduled frame or by the timeout, whichever is first,
// and records when each frame was sent.
class timed_port final : public hal::can_port {
 public:
  explicit timed_port(fakes::manual_clock& c) : clock_(&c) {}
  std::deque<std::pair<hal::millis, hal::can_frame>> schedule;  // ascending times
  std::vector<std::pair<hal::millis, hal::can_frame>> sent;

 private:
  core::status do_send(const hal::can_frame& f) override {
    sent.emplace_back(clock_->now_ms(), f);
    return core::status::ok;
  }
  core::result<std::size_t> do_poll(core::ring<hal::can_frame>& rx, hal::millis timeout_ms) override {
    const hal::millis now = clock_->now_ms();
    if (!schedule.empty() && hal::elapsed_ms(now, schedule.front().first) <= timeout_ms) {
      if (!hal::reached(now, schedule.front().first)) clock_->set(schedule.front().first);
    } else {
      clock_->advance(timeout_ms);
    }
    std::size_t n = 0;
    while (!schedule.empty() && hal::reached(clock_->now_ms(), schedule.front().first) && !rx.full()) {
      rx.push(schedule.front().second);
      schedule.pop_front();
      ++n;
    }
    return n;
  }
  fakes::manual_clock* clock_;
};

}  // namespace

TEST_CASE("the heartbeat keeps its 100 ms period while the controller waits for sensor sets") {
  // Sets arrive every 100 ms, each just before a heartbeat is due: the
  // waits must not sleep past it.
  fakes::manual_clock clock{1000};
  timed_port port{clock};
  can::robot link{port, clock};
  for (int k = 0; k < 100; ++k) {
    for (const auto& f : test::cycle_frames(static_cast<std::uint8_t>(k))) {
      port.schedule.emplace_back(static_cast<hal::millis>(1000 + 99 + 100 * k), f);
    }
  }
  int sets = 0;
  while (hal::elapsed_ms(1000, clock.now_ms()) < 10000) {
    if (link.wait_sensors(300).ok()) ++sets;
  }
  CHECK(sets == 100);
  std::vector<hal::millis> at;
  for (const auto& [t, f] : port.sent) {
    if (f.id == id::controller_status && hal::elapsed_ms(1000, t) <= 10000) at.push_back(t);
  }
  CHECK(at.size() == 101);  // t = 0, 100, ..., 10000 ms
  hal::millis worst = 0;
  for (std::size_t i = 1; i < at.size(); ++i) worst = std::max(worst, hal::elapsed_ms(at[i - 1], at[i]));
  CHECK(worst <= 100);
}
