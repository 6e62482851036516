// The single-slot publisher: the writer never waits for a reader (it drops
// instead), readers get the latest frame only, and the rate gate admits at
// most one frame per interval.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include "rprime/view/publisher.hpp"

using rprime::view::publisher;
using rprime::view::rate_gate;
using rprime::view::snapshot;

namespace {
snapshot frame(std::uint64_t step) {
  snapshot s;
  s.step = step;
  s.x_mm = static_cast<double>(step);
  return s;
}
}  // namespace

TEST_CASE("a reader gets the latest frame, each once") {
  publisher p;
  snapshot out;
  CHECK_FALSE(p.read(out));
  REQUIRE(p.try_publish(frame(1)));
  REQUIRE(p.try_publish(frame(2)));
  REQUIRE(p.read(out));
  CHECK(out.seq == 2);
  CHECK(out.step == 2);  // frame 1 was replaced, not queued
  CHECK_FALSE(p.read(out, out.seq));
  REQUIRE(p.try_publish(frame(3)));
  REQUIRE(p.read(out, 2));
  CHECK(out.step == 3);
  CHECK(p.published() == 3);
  CHECK(p.dropped() == 0);
}

TEST_CASE("the writer drops instead of waiting while a reader holds the slot") {
  publisher p;
  REQUIRE(p.try_publish(frame(1)));
  bool accepted = true;
  p.with_latest([&](const snapshot& s) {
    CHECK(s.step == 1);
    // Same thread: a waiting writer would deadlock here.
    accepted = p.try_publish(frame(2));
  });
  CHECK_FALSE(accepted);
  CHECK(p.dropped() == 1);
  CHECK(p.published() == 1);
  REQUIRE(p.try_publish(frame(3)));
  snapshot out;
  REQUIRE(p.read(out));
  CHECK(out.step == 3);
  CHECK(out.seq == 2);
}

TEST_CASE("concurrent readers see whole frames and the writer always finishes") {
  publisher p;
  std::atomic<bool> done{false};
  std::atomic<int> torn{0};
  std::atomic<std::uint64_t> reads{0};
  auto reader = [&] {
    snapshot s;
    std::uint64_t last = 0;
    while (!done.load()) {
      if (p.read(s, last)) {
        if (s.x_mm != static_cast<double>(s.step)) torn.fetch_add(1);
        if (s.seq <= last) torn.fetch_add(1);
        last = s.seq;
        reads.fetch_add(1);
      }
    }
  };
  std::thread a(reader), b(reader);
  constexpr std::uint64_t n = 200000;
  for (std::uint64_t i = 1; i <= n; ++i) (void)p.try_publish(frame(i));
  done = true;
  a.join();
  b.join();
  CHECK(torn.load() == 0);
  CHECK(p.published() + p.dropped() == n);
  CHECK(reads.load() > 0);
}

TEST_CASE("the rate gate admits one frame per interval") {
  rate_gate g(50);
  CHECK(g.due(1000));
  CHECK_FALSE(g.due(1001));
  CHECK_FALSE(g.due(1049));
  CHECK(g.due(1050));
  CHECK_FALSE(g.due(1099));
  CHECK(g.due(5000));  // after a pause: due at once, then 50 ms on
  CHECK_FALSE(g.due(5049));
  int admitted = 0;
  for (std::uint64_t t = 10000; t < 11000; ++t) admitted += g.due(t) ? 1 : 0;
  CHECK(admitted == 20);  // 20 Hz
}
