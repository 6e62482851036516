// Consistent sensor sets from per-cycle frames: complete, incomplete, stale,
// duplicated and wrapped cycle counters.
#include <catch2/catch.hpp>

#include "can_test_util.hpp"
#include "rprime/can/sensor_assembler.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

// Feeds one encoded frame, received at `now_ms`. Returns whether it completed a set.
bool feed(sensor_assembler& a, const hal::can_frame& f, rx_counters& rx, hal::millis now_ms = 0) {
  const auto d = decode(f);
  REQUIRE(d.ok());
  return d.value().k == kind::bump ? a.feed(d.value().bump, now_ms, rx) : a.feed(d.value().sonar, now_ms, rx);
}

// Feeds a whole cycle at `now_ms`. Returns whether its last frame completed a set.
bool feed_cycle(sensor_assembler& a, const test::cycle_data& c, rx_counters& rx, hal::millis now_ms) {
  bool done = false;
  for (const auto& f : test::cycle_frames(c)) done = feed(a, f, rx, now_ms);
  return done;
}

}  // namespace

TEST_CASE("a set completes with its last frame, in any order") {
  test::cycle_data c;
  c.cycle = 5;
  c.valid_mask = 0b1011101;
  c.bump_right = true;
  auto frames = test::cycle_frames(c);
  const int orders[3][4] = {{0, 1, 2, 3}, {3, 2, 1, 0}, {1, 3, 0, 2}};
  for (const auto& order : orders) {
    sensor_assembler a;
    rx_counters rx;
    for (int k = 0; k < 4; ++k) {
      const bool done = feed(a, frames[static_cast<std::size_t>(order[k])], rx);
      CHECK(done == (k == 3));
    }
    REQUIRE(a.has_set());
    const sensor_set& s = a.latest();
    CHECK(s.cycle == 5);
    CHECK(s.valid_mask == 0b1011101);
    for (std::size_t i = 0; i < 7; ++i) CHECK(s.range_mm[i] == c.range_mm[i]);
    CHECK(s.bump_state().right);
    CHECK_FALSE(s.bump_state().left);
    CHECK(rx.stale == 0);
    CHECK(rx.incomplete == 0);
  }
}

TEST_CASE("a set missing a frame is never used and counts as incomplete") {
  sensor_assembler a;
  rx_counters rx;
  auto c1 = test::cycle_frames(1);
  CHECK_FALSE(feed(a, c1[0], rx));
  CHECK_FALSE(feed(a, c1[2], rx));
  CHECK_FALSE(feed(a, c1[3], rx));  // sonar_b of cycle 1 never comes
  CHECK_FALSE(a.has_set());
  auto c2 = test::cycle_frames(2);
  for (std::size_t k = 0; k < 3; ++k) CHECK_FALSE(feed(a, c2[k], rx));
  CHECK(rx.incomplete == 1);
  CHECK(feed(a, c2[3], rx));
  CHECK(a.latest().cycle == 2);
  // The late sonar_b of cycle 1 is now stale.
  CHECK_FALSE(feed(a, c1[1], rx));
  CHECK(rx.stale == 1);
  CHECK(a.latest().cycle == 2);
}

TEST_CASE("frames of an old or repeated cycle are stale and change nothing") {
  sensor_assembler a;
  rx_counters rx;
  for (const auto& f : test::cycle_frames(10)) feed(a, f, rx);
  REQUIRE(a.latest().cycle == 10);
  test::cycle_data old;
  old.cycle = 10;
  old.range_mm.fill(222);
  for (const auto& f : test::cycle_frames(old)) CHECK_FALSE(feed(a, f, rx));  // replay of cycle 10
  old.cycle = 9;
  for (const auto& f : test::cycle_frames(old)) CHECK_FALSE(feed(a, f, rx));
  CHECK(rx.stale == 8);
  CHECK(a.latest().range_mm[0] == 1000);
  // A frame repeated inside the cycle being built is stale too.
  auto c11 = test::cycle_frames(11);
  CHECK_FALSE(feed(a, c11[0], rx));
  CHECK_FALSE(feed(a, c11[0], rx));
  CHECK(rx.stale == 9);
  // An older cycle while 11 is being built.
  auto c8 = test::cycle_frames(8);
  CHECK_FALSE(feed(a, c8[1], rx));
  CHECK(rx.stale == 10);
  for (std::size_t k = 1; k < 4; ++k) feed(a, c11[k], rx);
  CHECK(a.latest().cycle == 11);
  CHECK(rx.incomplete == 0);
}

TEST_CASE("the cycle counter wraps from 255 to 0") {
  sensor_assembler a;
  rx_counters rx;
  for (const auto& f : test::cycle_frames(255)) feed(a, f, rx);
  bool done = false;
  for (const auto& f : test::cycle_frames(0)) done = feed(a, f, rx);
  CHECK(done);
  CHECK(a.latest().cycle == 0);
  CHECK(rx.stale == 0);
}

TEST_CASE("reset() accepts any cycle next (a restarted robot)") {
  sensor_assembler a;
  rx_counters rx;
  for (const auto& f : test::cycle_frames(100)) feed(a, f, rx);
  for (const auto& f : test::cycle_frames(97)) CHECK_FALSE(feed(a, f, rx));  // late frames
  a.reset();
  CHECK_FALSE(a.has_set());
  CHECK(a.run() == 0);
  bool done = false;
  for (const auto& f : test::cycle_frames(97)) done = feed(a, f, rx);
  CHECK(done);
  CHECK(a.latest().cycle == 97);
}

TEST_CASE("a frame from a future cycle starts a new epoch: it never blinds, and is never combined") {
  // After a loss, one in-spec sonar_a 30 cycles ahead, then the robot's own
  // cycles go on at 100 ms.
  sensor_assembler a;
  rx_counters rx;
  hal::millis t = 0;
  for (std::uint8_t c = 1; c <= 5; ++c, t += 100) REQUIRE(feed_cycle(a, test::cycle_data{c}, rx, t));
  a.reset();
  test::cycle_data ghost;
  ghost.cycle = 5 + 30;
  ghost.range_mm = {1111, 2222, 3333, 3000, 3000, 3000, 3000};
  CHECK_FALSE(feed(a, test::cycle_frames(ghost)[0], rx, t));
  std::uint32_t sets = 0;
  for (std::uint8_t c = 6; c < 6 + 40; ++c) {
    t += 100;
    test::cycle_data d;
    d.cycle = c;
    if (feed_cycle(a, d, rx, t)) {
      ++sets;
      CHECK(a.latest().cycle == c);
      CHECK(a.latest().range_mm[0] == 1000);  // never the ghost's 1111
    }
  }
  CHECK(sets == 40);  // the first cycle after it is already a set
  CHECK(rx.stale == 0);
  CHECK(rx.incomplete == 1);  // the ghost's partial set, abandoned
  CHECK(a.run() == 40);
}

TEST_CASE("frames received more than one period apart are never one set") {
  sensor_assembler a;
  rx_counters rx;
  test::cycle_data c;
  c.cycle = 9;
  c.range_mm[0] = 1234;
  const auto old = test::cycle_frames(c);
  CHECK_FALSE(feed(a, old[0], rx, 1000));  // sonar_a of cycle 9 ...
  c.range_mm[0] = 1000;
  const auto fresh = test::cycle_frames(c);
  CHECK_FALSE(feed(a, fresh[1], rx, 1101));  // ... and the rest of cycle 9 just over 100 ms later
  CHECK_FALSE(feed(a, fresh[2], rx, 1101));
  CHECK_FALSE(feed(a, fresh[3], rx, 1101));
  CHECK_FALSE(a.has_set());
  CHECK(rx.incomplete == 1);
  // Within one period it is a set.
  sensor_assembler b;
  CHECK_FALSE(feed(b, fresh[0], rx, 1000));
  CHECK_FALSE(feed(b, fresh[1], rx, 1050));
  CHECK_FALSE(feed(b, fresh[2], rx, 1080));
  CHECK(feed(b, fresh[3], rx, 1100));
}

TEST_CASE("a cycle that jumps is a new epoch, and a repeated set never advances the run") {
  sensor_assembler a;
  rx_counters rx;
  hal::millis t = 0;
  for (std::uint8_t c = 10; c < 13; ++c, t += 100) REQUIRE(feed_cycle(a, test::cycle_data{c}, rx, t));
  CHECK(a.run() == 3);
  REQUIRE(feed_cycle(a, test::cycle_data{200}, rx, t));  // the robot restarted its counter
  CHECK(a.latest().cycle == 200);
  CHECK(a.run() == 1);
  t += 100;
  CHECK_FALSE(feed_cycle(a, test::cycle_data{200}, rx, t));  // the same set again
  CHECK(rx.stale == 4);
  CHECK(a.run() == 1);
  a.reset();
  for (int k = 0; k < 5; ++k, t += 100) feed_cycle(a, test::cycle_data{163}, rx, t);  // one set, re-sent
  CHECK(a.run() == 1);
  REQUIRE(feed_cycle(a, test::cycle_data{164}, rx, t));
  CHECK(a.run() == 2);
}
