#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"

using namespace rprime;

TEST_CASE("elapsed_ms and reached are correct across the 32-bit wrap", "[hal][clock]") {
  const hal::millis before = 0xFFFFFFF0u;
  const hal::millis after = 0x00000010u;
  CHECK(hal::elapsed_ms(before, after) == 0x20u);
  CHECK(hal::reached(after, before));
  CHECK_FALSE(hal::reached(before, after));
  CHECK(hal::reached(5, 5));
}

TEST_CASE("manual_clock only moves when told", "[hal][clock]") {
  fakes::manual_clock c{100};
  CHECK(c.now_ms() == 100);
  c.advance(250);
  CHECK(c.now_ms() == 350);
}

TEST_CASE("motor passes velocities and stops to its backend in order", "[hal][motor]") {
  fakes::fake_motor m;
  REQUIRE(m.set_velocity({250, 0}) == core::status::ok);
  REQUIRE(m.set_velocity({0, -60}) == core::status::ok);
  REQUIRE(m.stop() == core::status::ok);
  REQUIRE(m.log.size() == 3);
  CHECK(m.log[0].cmd == hal::velocity{250, 0});
  CHECK(m.log[1].cmd == hal::velocity{0, -60});
  CHECK(m.log[2].stop);
  CHECK(m.stops() == 1);
  CHECK(m.last() == hal::velocity{0, 0});
}

TEST_CASE("sonar rejects channels past its count", "[hal][sonar]") {
  fakes::fake_sonar s{7};
  s.set(6, 1234);
  CHECK(s.read(6).ok());
  CHECK(s.read(6).value().range_mm == 1234);
  CHECK(s.read(7).error() == core::status::out_of_range);
  CHECK(s.reads == 2);  // two reads of channel 6; the out-of-range one never reached the backend
}

TEST_CASE("can_port rejects frames that cannot exist on the bus", "[hal][can]") {
  fakes::fake_can_port p;
  hal::can_frame f;
  f.id = 0x800;  // 12 bits
  CHECK(p.send(f) == core::status::invalid_argument);
  f.id = 0x7FF;
  f.dlc = 9;
  CHECK(p.send(f) == core::status::invalid_argument);
  f.dlc = 8;
  CHECK(p.send(f) == core::status::ok);
  f.extended = true;
  f.id = 0x1FFFFFFF;
  CHECK(p.send(f) == core::status::ok);
  CHECK(p.sent.size() == 2);
}

TEST_CASE("fixed_ring is a FIFO that refuses to overfill", "[hal][ring]") {
  core::fixed_ring<int, 4> r;
  core::ring<int>& erased = r;
  CHECK(erased.capacity() == 4);
  for (int i = 1; i <= 4; ++i) CHECK(erased.push(i));
  CHECK(erased.full());
  CHECK_FALSE(erased.push(5));
  int v = 0;
  CHECK(erased.pop(v));
  CHECK(v == 1);
  CHECK(erased.push(6));
  CHECK(erased[0] == 2);
  CHECK(erased[3] == 6);
  CHECK(erased.size() == 4);
  // Around the end of the storage several times: still first in, first out.
  erased.clear();
  CHECK(erased.push(0));
  for (int i = 1; i < 20; ++i) {
    CHECK(erased.push(i));
    CHECK(erased.pop(v));
    CHECK(v == i - 1);
  }
  CHECK(erased.size() == 1);
  CHECK(erased[0] == 19);
}

TEST_CASE("byte stream fake reports a closed peer as link_down", "[hal][stream]") {
  fakes::fake_byte_stream s;
  s.push({1, 2, 3});
  std::uint8_t buf[8];
  auto r = s.read(buf, sizeof buf);
  REQUIRE(r.ok());
  CHECK(r.value() == 3);
  s.closed = true;
  CHECK(s.read(buf, sizeof buf).error() == core::status::link_down);
  const std::uint8_t out[1] = {9};
  CHECK(s.write(out, 1).error() == core::status::link_down);
}
