// The CAN message codec: known-answer layouts, round trips, and every way a
// frame can be rejected.
#include <catch2/catch.hpp>

#include "rprime/can/messages.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

hal::can_frame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::can_frame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

message must_decode(const hal::can_frame& f) {
  const auto r = decode(f);
  REQUIRE(r.ok());
  return r.value();
}

hal::can_frame must_encode(const core::result<hal::can_frame>& r) {
  REQUIRE(r.ok());
  return r.value();
}

}  // namespace

TEST_CASE("motor_cmd layout is little-endian with omega in 0.01 deg/s") {
  const hal::can_frame f = must_encode(encode(velocity_command(-150, 60, 0x42)));
  CHECK(f.id == 0x100);
  CHECK(f.dlc == 7);
  CHECK_FALSE(f.extended);
  // mode 0, action 255, v = -150 = 0xFF6A, omega = 6000 = 0x1770, cycle 0x42
  const std::uint8_t want[7] = {0x00, 0xFF, 0x6A, 0xFF, 0x70, 0x17, 0x42};
  for (int i = 0; i < 7; ++i) CHECK(f.data[i] == want[i]);
}

TEST_CASE("sonar_a layout: cycle, valid bits, three u16 ranges") {
  sonar_msg m;
  m.part = 0;
  m.cycle = 7;
  m.valid_bits = 0b011;
  m.range_mm[0] = 0x1234;
  m.range_mm[1] = 5000;
  m.range_mm[2] = 0xFFFF;  // no echo: not a reading, so not range-checked
  const hal::can_frame f = must_encode(encode(m));
  CHECK(f.id == 0x200);
  CHECK(f.dlc == 8);
  const std::uint8_t want[8] = {7, 0b011, 0x34, 0x12, 0x88, 0x13, 0xFF, 0xFF};
  for (int i = 0; i < 8; ++i) CHECK(f.data[i] == want[i]);
}

TEST_CASE("every message round-trips through encode and decode") {
  SECTION("stop") {
    for (auto why : {stop_reason::commanded, stop_reason::link_lost, stop_reason::shutdown}) {
      stop_msg m;
      m.reason = why;
      const message d = must_decode(must_encode(encode(m)));
      CHECK(d.k == kind::stop);
      CHECK(d.stop.reason == why);
    }
  }
  SECTION("motor_cmd, velocity extremes") {
    for (std::int16_t v : {std::int16_t{-32768}, std::int16_t{-1}, std::int16_t{0}, std::int16_t{32767}}) {
      motor_cmd_msg m;
      m.v_mm_s = v;
      m.omega_cdeg_s = static_cast<std::int16_t>(-v - 1);
      m.cycle = 255;
      const message d = must_decode(must_encode(encode(m)));
      REQUIRE(d.k == kind::motor_cmd);
      CHECK(d.motor.mode == motor_mode::velocity);
      CHECK(d.motor.action == no_action);
      CHECK(d.motor.v_mm_s == v);
      CHECK(d.motor.omega_cdeg_s == m.omega_cdeg_s);
      CHECK(d.motor.cycle == 255);
    }
  }
  SECTION("motor_cmd, every action") {
    for (std::uint8_t a = 0; a < core::action_count; ++a) {
      const message d = must_decode(must_encode(encode(action_command(static_cast<core::action>(a), a))));
      CHECK(d.motor.mode == motor_mode::action);
      CHECK(d.motor.action == a);
      CHECK(d.motor.cycle == a);
    }
  }
  SECTION("sonar parts") {
    for (std::uint8_t part = 0; part < sonar_frame_count; ++part) {
      sonar_msg m;
      m.part = part;
      m.cycle = static_cast<std::uint8_t>(200 + part);
      m.valid_bits = part == 2 ? 1 : 0b110;
      for (std::uint8_t i = 0; i < m.count(); ++i) m.range_mm[i] = static_cast<std::uint16_t>(1000 * part + 200 + i);
      const hal::can_frame f = must_encode(encode(m));
      CHECK(f.id == 0x200u + part);
      CHECK(f.dlc == (part == 2 ? 4 : 8));
      const message d = must_decode(f);
      REQUIRE(d.k == kind::sonar);
      CHECK(d.sonar.part == part);
      CHECK(d.sonar.cycle == m.cycle);
      CHECK(d.sonar.valid_bits == m.valid_bits);
      CHECK(d.sonar.first_disc() == 3 * part);
      for (std::uint8_t i = 0; i < m.count(); ++i) CHECK(d.sonar.range_mm[i] == m.range_mm[i]);
    }
  }
  SECTION("bump") {
    bump_msg m;
    m.cycle = 9;
    m.bump_right = true;
    m.stall_left = true;
    const message d = must_decode(must_encode(encode(m)));
    REQUIRE(d.k == kind::bump);
    CHECK(d.bump.cycle == 9);
    CHECK_FALSE(d.bump.bump_left);
    CHECK(d.bump.bump_right);
    CHECK(d.bump.stall_left);
    CHECK_FALSE(d.bump.stall_right);
  }
  SECTION("status, both sides") {
    status_msg m{250, 2, 65535, 1234, 7};
    const message r = must_decode(must_encode(encode_robot_status(m)));
    CHECK(r.k == kind::robot_status);
    CHECK(r.status.seq == 250);
    CHECK(r.status.state == 2);
    CHECK(r.status.rx_errors == 65535);
    CHECK(r.status.bus_errors == 1234);
    CHECK(r.status.events == 7);
    m.state = 1;
    const message c = must_decode(must_encode(encode_controller_status(m)));
    CHECK(c.k == kind::controller_status);
    CHECK(c.status.state == 1);
  }
}

TEST_CASE("velocity_command saturates omega beyond the int16 range of 0.01 deg/s") {
  CHECK(velocity_command(0, 327, 0).omega_cdeg_s == 32700);
  CHECK(velocity_command(0, 400, 0).omega_cdeg_s == 32767);
  CHECK(velocity_command(0, -400, 0).omega_cdeg_s == -32768);
}

TEST_CASE("encoders refuse fields outside their signals") {
  motor_cmd_msg m = action_command(core::action::backward, 0);
  m.action = 4;
  CHECK(encode(m).error() == core::status::invalid_argument);
  m = velocity_command(0, 0, 0);
  m.action = 1;  // velocity mode carries no action
  CHECK(encode(m).error() == core::status::invalid_argument);
  m = velocity_command(0, 0, 0);
  m.mode = static_cast<motor_mode>(2);
  CHECK(encode(m).error() == core::status::invalid_argument);
  sonar_msg s;
  s.part = 3;
  CHECK(encode(s).error() == core::status::invalid_argument);
  s.part = 2;
  s.valid_bits = 0b10;  // sonar_c has one disc
  CHECK(encode(s).error() == core::status::invalid_argument);
  status_msg st;
  st.state = 4;
  CHECK(encode_robot_status(st).error() == core::status::invalid_argument);
  st.state = 2;  // controller states are 0..1
  CHECK(encode_controller_status(st).error() == core::status::invalid_argument);
  stop_msg sp;
  sp.reason = static_cast<stop_reason>(3);
  CHECK(encode(sp).error() == core::status::invalid_argument);
}

TEST_CASE("a DLC other than the message's is rejected as truncated, for every message") {
  for (const message_def& m : messages) {
    for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
      if (dlc == m.dlc) continue;
      hal::can_frame f;
      f.id = m.id;
      f.dlc = dlc;
      INFO(m.name << " dlc " << int{dlc});
      CHECK(decode(f).error() == core::status::truncated);
    }
  }
}

TEST_CASE("unknown, extended and error frames are rejected") {
  CHECK(decode(frame(0x123, {1, 2})).error() == core::status::not_found);
  CHECK(decode(frame(0x7FF, {})).error() == core::status::not_found);
  hal::can_frame ext = must_encode(encode(velocity_command(0, 0, 0)));
  ext.extended = true;  // 0x100 as a 29-bit id is not ours
  CHECK(decode(ext).error() == core::status::not_found);
  hal::can_frame err;
  err.error = true;
  err.id = error_class::bus_off;
  err.dlc = 8;
  CHECK(decode(err).error() == core::status::bus_error);
}

TEST_CASE("values outside a signal's range and stray bits are rejected") {
  CHECK(decode(frame(0x010, {3})).error() == core::status::out_of_range);                         // stop reason
  CHECK(decode(frame(0x100, {2, 0xFF, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);    // mode
  CHECK(decode(frame(0x100, {1, 4, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);       // action 4
  CHECK(decode(frame(0x100, {1, 0xFF, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);    // action mode, none
  CHECK(decode(frame(0x100, {0, 2, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);       // velocity + action
  CHECK(decode(frame(0x200, {0, 0x08, 0, 0, 0, 0, 0, 0})).error() == core::status::out_of_range); // valid bit 3
  CHECK(decode(frame(0x202, {0, 0x02, 0, 0})).error() == core::status::out_of_range);             // sonar_c valid1
  CHECK(decode(frame(0x210, {0, 0x10})).error() == core::status::out_of_range);                   // bump bit 4
  CHECK(decode(frame(0x300, {0, 4, 0, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);    // robot state
  CHECK(decode(frame(0x301, {0, 2, 0, 0, 0, 0, 0, 0})).error() == core::status::out_of_range);    // controller state
  // An echo outside the sonar's 200..5000 mm is impossible; a range without an echo is not read.
  CHECK(decode(frame(0x202, {1, 1, 0x00, 0x00})).error() == core::status::out_of_range);          // 0 mm, valid
  CHECK(decode(frame(0x202, {1, 1, 0xC7, 0x00})).error() == core::status::out_of_range);          // 199 mm
  CHECK(decode(frame(0x202, {1, 1, 0x89, 0x13})).error() == core::status::out_of_range);          // 5001 mm
  CHECK(decode(frame(0x202, {1, 1, 0xFF, 0xFF})).error() == core::status::out_of_range);          // 65535 mm
  CHECK(decode(frame(0x202, {1, 1, 0xC8, 0x00})).ok());                                     // 200 mm
  CHECK(decode(frame(0x202, {1, 0, 0x00, 0x00})).ok());                                     // no echo
  CHECK(decode(frame(0x202, {1, 0, 0xFF, 0xFF})).ok());
  // Bytes past the DLC are not part of the frame and do not matter.
  hal::can_frame f = frame(0x202, {1, 1, 0x88, 0x13});
  f.data[5] = 0xAA;
  CHECK(decode(f).ok());
}

TEST_CASE("rx_counters classify decode failures") {
  rx_counters rx;
  hal::can_frame f;
  rx.count_error(core::status::not_found, f);
  rx.count_error(core::status::truncated, f);
  rx.count_error(core::status::out_of_range, f);
  f.error = true;
  f.id = error_class::protocol;
  rx.count_error(core::status::bus_error, f);
  f.id = error_class::bus_off | error_class::controller;
  rx.count_error(core::status::bus_error, f);
  CHECK(rx.unknown_id == 1);
  CHECK(rx.wrong_dlc == 1);
  CHECK(rx.bad_value == 1);
  CHECK(rx.error_frames == 2);
  CHECK(rx.bus_off == 1);
  CHECK(rx.rejected() == 3);
}

TEST_CASE("the message table orders priorities and finds signals") {
  CHECK(messages[0].id == id::stop);
  CHECK(messages[1].id == id::motor_cmd);
  for (std::size_t i = 2; i < message_count; ++i) CHECK(messages[i].id > id::motor_cmd);
  REQUIRE(find_message(id::motor_cmd) != nullptr);
  CHECK(find_signal(*find_message(id::motor_cmd), "omega") == 3);
  CHECK(find_signal(*find_message(id::motor_cmd), "omeg") == -1);
  CHECK(find_message(0x555) == nullptr);
}
