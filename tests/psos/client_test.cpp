// The connection state machine against a scripted fake robot: sync,
// out-of-order replies, timeouts, a still-open robot, keep-alive, link loss,
// reconnect, close; and the HAL backend on top of it.
#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "psos_test_util.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/psos/client.hpp"

using namespace rprime;
using namespace rprime::psos;
using bytes = std::vector<std::uint8_t>;

namespace {

struct rig : test::wire_rig {
  rig() : wire_rig(1000) {}

  psos::robot bot{wire, clock};
  client& c = bot.link();

  std::vector<std::uint8_t> types() {
    std::vector<std::uint8_t> t;
    for (const auto& p : take()) t.push_back(p.type);
    return t;
  }
  void reply(const bytes& b) {
    wire.push(b);
    (void)c.poll();
  }
  void step(hal::millis ms) {
    clock.advance(ms);
    (void)c.poll();
  }
  // Runs the happy handshake to connected.
  void connect() {
    c.start();
    REQUIRE(types() == std::vector<std::uint8_t>{0});
    reply(test::bytes_of(pulse()));
    REQUIRE(types() == std::vector<std::uint8_t>{1});
    reply(test::bytes_of(open()));
    REQUIRE(types() == std::vector<std::uint8_t>{2});
    reply(test::sync2_reply("rprime-sim", "Pioneer", "psos1m"));
    REQUIRE(types() == std::vector<std::uint8_t>{1});  // OPEN
    REQUIRE(c.state() == link_state::opening);
    reply(test::sip_bytes());
    REQUIRE(c.connected());
  }
};

std::size_t count_type(const std::vector<test::sent_packet>& ps, std::uint8_t t) {
  std::size_t n = 0;
  for (const auto& p : ps) n += p.type == t ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("handshake: SYNC0, SYNC1, SYNC2, identity, OPEN, first SIP", "[psos][client]") {
  rig r;
  CHECK(r.c.state() == link_state::idle);
  r.connect();
  CHECK(std::string(r.c.robot_name()) == "rprime-sim");
  CHECK(std::string(r.c.robot_class()) == "Pioneer");
  CHECK(std::string(r.c.robot_subclass()) == "psos1m");
  CHECK(&r.c.profile() == &profiles[0]);
  CHECK(r.c.stats().connects == 1);
  CHECK(r.c.stats().sync_attempts == 1);
  CHECK(r.c.sip_seq() == 1);
}

TEST_CASE("junk before and between replies is tolerated", "[psos][client]") {
  rig r;
  r.c.start();
  (void)r.take();
  r.reply({'W', 'M', 'S', '2', '\r', 0x00, 0xFA});
  r.reply(test::bytes_of(pulse()));
  CHECK(r.types() == std::vector<std::uint8_t>{1});
  CHECK(r.c.rx_stats().junk_bytes == 7);
}

TEST_CASE("an out-of-order sync reply restarts at SYNC0", "[psos][client]") {
  rig r;
  r.c.start();
  (void)r.take();
  r.reply(test::bytes_of(open()));  // SYNC1's echo while waiting for SYNC0's
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  CHECK(r.c.stats().sync_out_of_order == 1);
  r.reply(test::bytes_of(pulse()));
  CHECK(r.types() == std::vector<std::uint8_t>{1});
  r.reply(test::bytes_of(pulse()));  // a late duplicate SYNC0 echo at step 1
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  CHECK(r.c.stats().sync_out_of_order == 2);
  CHECK(r.c.state() == link_state::syncing);
  CHECK(r.c.stats().sync_attempts == 3);
}

TEST_CASE("a silent robot: SYNC resent on timeout, then restarted, forever", "[psos][client]") {
  rig r;  // defaults: 500 ms timeout, 2 retries
  r.c.start();
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  r.step(499);
  CHECK(r.take().empty());
  r.step(1);
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  CHECK(r.c.stats().sync_timeouts == 1);
  r.reply(test::bytes_of(pulse()));
  CHECK(r.types() == std::vector<std::uint8_t>{1});
  for (int i = 0; i < 3; ++i) {  // SYNC1 sent, resent twice, then back to SYNC0
    r.step(500);
  }
  CHECK(r.types() == std::vector<std::uint8_t>{1, 1, 0});
  CHECK(r.c.stats().sync_timeouts == 4);
  CHECK(r.c.stats().sync_attempts == 2);
}

TEST_CASE("a robot still open from an old session is closed, then synced", "[psos][client]") {
  rig r;
  r.c.start();
  (void)r.take();
  r.reply(test::sip_bytes({}, 0, sip_stopped));  // answers SYNC0 with a SIP
  CHECK(r.types() == std::vector<std::uint8_t>{2});  // CLOSE
  CHECK(r.c.state() == link_state::closing_stale);
  CHECK(r.c.stats().still_open == 1);
  r.reply(test::sip_bytes({}, 0, sip_moving));  // in flight before CLOSE landed
  r.step(299);
  CHECK(r.take().empty());
  r.step(1);
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("x", "Pioneer", "pionat"));
  r.reply(test::sip_bytes());
  CHECK(r.c.connected());
  CHECK(&r.c.profile() == &profiles[1]);
  CHECK(r.c.stats().still_open == 1);
}

TEST_CASE("no SIP after OPEN: sync again", "[psos][client]") {
  rig r;
  r.c.start();
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("", "Pioneer", "psos1x"));
  (void)r.take();
  CHECK(r.c.state() == link_state::opening);
  CHECK(&r.c.profile() == &profiles[0]);
  r.step(1000);
  CHECK(r.c.stats().open_timeouts == 1);
  CHECK(r.types() == std::vector<std::uint8_t>{0});
}

TEST_CASE("PULSE only after 500 ms with nothing sent", "[psos][client]") {
  rig r;
  r.connect();
  (void)r.take();
  for (int i = 0; i < 4; ++i) {  // SIPs keep the link up; nothing sent for 499 ms
    r.clock.advance(100);
    r.reply(test::sip_bytes());
  }
  r.step(99);
  CHECK(r.take().empty());
  r.step(1);
  CHECK(r.types() == std::vector<std::uint8_t>{0});
  CHECK(r.c.stats().pulses == 1);
  // A motion command resets the idle timer.
  r.step(300);
  r.reply(test::sip_bytes());
  REQUIRE(r.bot.motor().set_velocity({100, 10}) == core::status::ok);
  CHECK(r.types() == std::vector<std::uint8_t>{11, 21});
  r.step(400);
  r.reply(test::sip_bytes());
  CHECK(r.take().empty());
  r.step(100);
  CHECK(r.types() == std::vector<std::uint8_t>{0});
}

TEST_CASE("link lost after 1 s without SIP: one stop, no motion, then reconnect", "[psos][client]") {
  rig r;
  r.connect();
  REQUIRE(r.bot.motor().set_velocity({200, 0}) == core::status::ok);
  (void)r.take();
  r.step(999);
  CHECK(r.c.connected());
  (void)r.take();  // a PULSE may have gone out
  r.clock.advance(1);
  const poll_events ev = r.c.poll();
  CHECK(ev.link_lost);
  CHECK_FALSE(r.c.connected());
  CHECK(r.c.lost());
  CHECK(r.c.stats().link_losses == 1);
  auto sent = r.take();
  REQUIRE(sent.size() == 3);  // VEL 0, RVEL 0, SYNC0
  CHECK(sent[0].type == 11);
  CHECK(sent[0].int_arg() == 0);
  CHECK(sent[1].type == 21);
  CHECK(sent[1].int_arg() == 0);
  CHECK(sent[2].type == 0);

  // The controller keeps trying: nothing reaches the wire.
  CHECK(r.bot.motor().set_velocity({200, 0}) == core::status::link_down);
  CHECK(r.bot.motor().stop() == core::status::link_down);
  CHECK(r.bot.sonar().read(0).error() == core::status::link_down);
  CHECK(r.bot.bump().read().error() == core::status::link_down);
  for (int i = 0; i < 10; ++i) r.step(500);
  sent = r.take();
  CHECK(count_type(sent, 11) == 0);
  CHECK(count_type(sent, 21) == 0);
  CHECK(count_type(sent, 0) >= 5);  // SYNC0 retries

  // The robot comes back (it was still open: answers with SIPs).
  r.reply(test::sip_bytes());
  CHECK(r.types() == std::vector<std::uint8_t>{2});
  r.step(300);
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("a", "Pioneer", "psos1m"));
  r.wire.push(test::sip_bytes());
  const poll_events up = r.c.poll();
  CHECK(up.connected);
  CHECK_FALSE(r.c.lost());
  CHECK(r.c.stats().connects == 2);
  (void)r.take();
  CHECK(r.bot.motor().set_velocity({200, 0}) == core::status::ok);
  CHECK(r.types() == std::vector<std::uint8_t>{11, 21});
}

TEST_CASE("a stream that fails while connected is a link loss at once", "[psos][client]") {
  rig r;
  r.connect();
  (void)r.take();
  r.wire.closed = true;
  const poll_events ev = r.c.poll();
  CHECK(ev.link_lost);
  CHECK(r.c.stats().stream_errors == 1);
  for (int i = 0; i < 5; ++i) r.step(100);
  CHECK(r.c.stats().stream_errors == 1);  // transitions, not polls
  CHECK(r.c.stats().link_losses == 1);
}

TEST_CASE("close() stops, sends CLOSE, goes idle", "[psos][client]") {
  rig r;
  r.connect();
  (void)r.take();
  CHECK(r.c.close() == core::status::ok);
  auto sent = r.take();
  REQUIRE(sent.size() == 3);
  CHECK(sent[0].type == 11);
  CHECK(sent[1].type == 21);
  CHECK(sent[2].type == 2);
  CHECK(r.c.state() == link_state::idle);
  r.step(5000);
  CHECK(r.take().empty());
}

TEST_CASE("a slow stream keeps partial writes queued in order", "[psos][client]") {
  rig r;
  r.connect();
  (void)r.take();
  r.wire.write_capacity = 4;
  REQUIRE(r.bot.motor().set_velocity({-300, 45}) == core::status::ok);
  for (int i = 0; i < 10; ++i) (void)r.c.flush();
  auto sent = r.take();
  REQUIRE(sent.size() == 2);
  CHECK(sent[0].int_arg() == -300);
  CHECK(sent[1].int_arg() == 45);
  r.wire.write_capacity = 0;  // stuck: the buffer fills, then would_block
  core::status s = core::status::ok;
  for (int i = 0; i < 100 && s == core::status::ok; ++i) s = r.bot.motor().set_velocity({1, 1});
  CHECK(s == core::status::would_block);
  CHECK(r.c.stats().tx_overflows >= 1);
}

TEST_CASE("a link loss or close() while a frame is half written finishes it before the stop", "[psos][client]") {
  for (const bool by_close : {false, true}) {
    DYNAMIC_SECTION((by_close ? "close()" : "link loss")) {
      rig r;
      r.connect();
      (void)r.take();
      r.wire.write_budget = 4;  // a slow UART: 4 of VEL 250's 9 bytes go out
      REQUIRE(r.bot.motor().set_velocity({250, 30}) == core::status::ok);
      REQUIRE(r.wire.sent.size() == 4);
      r.wire.write_budget = static_cast<std::size_t>(-1);
      if (by_close) {
        CHECK(r.c.close() == core::status::ok);
      } else {
        r.clock.advance(1000);
        REQUIRE(r.c.poll().link_lost);
      }
      parser_stats rx;
      const auto sent = test::packets_in(r.wire.sent, &rx);
      CHECK(rx.rejected() == 0);  // every frame reached the robot whole
      REQUIRE(sent.size() == 4);  // VEL 250 (its rest), VEL 0, RVEL 0, then CLOSE or SYNC0 (RVEL 30 dropped)
      CHECK(sent[0].type == 11);
      CHECK(sent[0].int_arg() == 250);
      CHECK(sent[1].type == 11);
      CHECK(sent[1].int_arg() == 0);
      CHECK(sent[2].type == 21);
      CHECK(sent[2].int_arg() == 0);
      CHECK(sent[3].type == (by_close ? 2 : 0));
    }
  }
}

TEST_CASE("backend: sonar latest per disc with age, stall bits, clamped motion", "[psos][backend]") {
  rig r;
  CHECK(r.bot.sonar().read(0).error() == core::status::link_down);
  CHECK(r.bot.motor().set_velocity({100, 0}) == core::status::link_down);
  CHECK(r.take().size() == 0);
  r.connect();
  CHECK(r.bot.sonar().channel_count() == 7);
  CHECK(r.bot.sonar().read(7).error() == core::status::out_of_range);
  auto s0 = r.bot.sonar().read(0);
  REQUIRE(s0.ok());
  CHECK_FALSE(s0.value().valid);

  r.reply(test::sip_bytes({{0, 10000}, {6, 5767}}));
  r.clock.advance(100);
  r.reply(test::sip_bytes({{1, 2000}}, 0x0001));
  r.clock.advance(50);
  s0 = r.bot.sonar().read(0);
  REQUIRE(s0.ok());
  CHECK(s0.value().valid);
  CHECK(s0.value().range_mm == 1734);
  CHECK(s0.value().age_ms == 150);
  CHECK(r.bot.sonar().read(1).value().age_ms == 50);
  CHECK(r.bot.sonar().read(1).value().range_mm == 347);
  CHECK(r.bot.sonar().read(6).value().range_mm == 1000);
  CHECK_FALSE(r.bot.sonar().read(3).value().valid);
  auto b = r.bot.bump().read();
  REQUIRE(b.ok());
  CHECK(b.value().left);
  CHECK_FALSE(b.value().right);

  (void)r.take();
  CHECK(r.bot.motor().set_velocity({1000, -250}) == core::status::ok);
  auto sent = r.take();
  REQUIRE(sent.size() == 2);
  CHECK(sent[0].int_arg() == 400);
  CHECK(sent[1].int_arg() == -100);
  CHECK(r.bot.motor().set_velocity({0, -60}) == core::status::ok);
  sent = r.take();
  REQUIRE(sent.size() == 2);
  CHECK(sent[0].int_arg() == 0);
  CHECK(sent[1].int_arg() == -60);
  CHECK(r.bot.motor().stop() == core::status::ok);
  CHECK(r.take().size() == 2);
}

TEST_CASE("backend: a disc no SIP carried since the (re)connect reads unread, not as a fresh no-echo",
          "[psos][backend]") {
  rig r;
  r.connect();  // the first SIP carried no reading
  for (std::uint8_t d = 0; d < 7; ++d) {
    const auto s = r.bot.sonar().read(d);
    REQUIRE(s.ok());
    CHECK(s.value().unread());
    CHECK(s.value().age_ms == hal::never);
    CHECK(s.value().range_mm == 0);
  }
  r.reply(test::sip_bytes({{2, 2000}}));
  r.clock.advance(100);
  const auto s2 = r.bot.sonar().read(2);
  REQUIRE(s2.ok());
  CHECK_FALSE(s2.value().unread());
  CHECK(s2.value().valid);
  CHECK(s2.value().age_ms == 100);
  CHECK(r.bot.sonar().read(1).value().unread());
  CHECK(r.bot.sonar().read(3).value().unread());

  // Lost and reconnected: the old session's readings do not carry over.
  r.step(1000);
  REQUIRE(r.c.lost());
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("a", "Pioneer", "psos1m"));
  r.reply(test::sip_bytes());
  REQUIRE(r.c.connected());
  CHECK(r.c.stats().connects == 2);
  CHECK(r.bot.sonar().read(2).value().unread());
  r.reply(test::sip_bytes({{2, 3000}}));
  CHECK(r.bot.sonar().read(2).value().valid);
  CHECK(r.bot.sonar().read(2).value().age_ms == 0);
}

namespace {

// Syncs `r` up to the SYNC2 reply naming `subclass` (nothing else taken).
void sync_as(rig& r, const std::string& name, const std::string& subclass) {
  r.c.start();
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply(name, "Pioneer", subclass));
}

}  // namespace

TEST_CASE("an unknown SYNC2 subclass is refused by name, never decoded with a guessed scale", "[psos][client]") {
  rig r;
  sync_as(r, "AMRISim", "p3dx-sh-lms9");
  CHECK(r.c.state() == link_state::refused);
  CHECK(std::string(to_string(r.c.state())).find("unknown robot subclass") != std::string::npos);
  const auto sent = r.take();
  CHECK(count_type(sent, 1) == 1);  // SYNC1 only: no OPEN went out
  r.reply(test::p2os_sip_bytes({{3, 2000}}));
  r.step(2000);
  CHECK_FALSE(r.c.connected());
  CHECK(r.c.stats().sips == 0);
  CHECK(r.take().empty());  // refused is final: no resync, no traffic
  CHECK(std::string(known_subclasses).find("p3dx") != std::string::npos);
}

TEST_CASE("a forced profile decodes whatever the subclass says", "[psos][client]") {
  fakes::manual_clock clock{1000};
  fakes::fake_byte_stream wire;
  client_config cfg;
  cfg.profile = &p3dx;
  psos::robot bot(wire, clock, cfg);
  bot.link().start();
  wire.push(test::bytes_of(pulse()));
  (void)bot.link().poll();
  wire.push(test::bytes_of(open()));
  (void)bot.link().poll();
  wire.push(test::sync2_reply("lab", "Pioneer", "p3dx-sh-lms9"));
  (void)bot.link().poll();
  CHECK(bot.link().state() == link_state::opening);
  wire.push(test::p2os_sip_bytes({{12, 3000}}));
  (void)bot.link().poll();
  CHECK(bot.link().connected());
  CHECK(&bot.link().profile() == &p3dx);
}

TEST_CASE("P2OS robot: ENABLE after OPEN, and motors off means no readings for the learner", "[psos][client][backend]") {
  rig r;
  sync_as(r, "MobileSim", "p3dx");
  auto sent = r.take();
  REQUIRE(sent.size() >= 2);
  CHECK(sent[sent.size() - 2].type == 1);  // OPEN
  CHECK(sent.back().type == 4);            // ENABLE 1
  CHECK(sent.back().int_arg() == 1);
  CHECK(r.c.stats().enables == 1);
  std::vector<std::pair<std::uint8_t, std::uint16_t>> all;
  for (std::uint8_t d = 0; d < 16; ++d) all.emplace_back(d, static_cast<std::uint16_t>(500 + 100 * d));
  r.reply(test::p2os_sip_bytes(all, false));  // still off
  REQUIRE(r.c.connected());
  CHECK_FALSE(r.c.motors_enabled());
  CHECK(r.bot.sonar().read(0).error() == core::status::unsupported);
  CHECK(r.bot.bump().read().error() == core::status::unsupported);
  r.step(500);
  r.reply(test::p2os_sip_bytes(all, false));
  CHECK(r.c.stats().enables == 1);  // at most one per enable_retry_ms
  r.step(500);
  r.reply(test::p2os_sip_bytes(all, false));
  CHECK(r.c.stats().enables == 2);
  r.reply(test::p2os_sip_bytes(all, true));
  CHECK(r.c.motors_enabled());
  // The encoder's channels from the P3-DX ring: 0 = disc 0, 3 = nearer of 3 and 4, 6 = disc 7.
  CHECK(r.bot.sonar().channel_count() == 7);
  CHECK(r.bot.sonar().read(0).value().range_mm == 500);
  CHECK(r.bot.sonar().read(3).value().range_mm == 800);
  CHECK(r.bot.sonar().read(5).value().range_mm == 1100);
  CHECK(r.bot.sonar().read(6).value().range_mm == 1200);
}

TEST_CASE("a PSOS robot gets no ENABLE, and the Pioneer 1 channels are its discs", "[psos][client][backend]") {
  rig r;
  r.connect();
  r.reply(test::sip_bytes({{0, 1000}, {1, 2000}, {2, 3000}, {3, 4000}, {4, 5000}, {5, 6000}, {6, 7000}}));
  CHECK(r.c.stats().enables == 0);
  for (std::uint8_t d = 0; d < 7; ++d) {
    const std::uint32_t raw = 1000u * (d + 1u);
    CHECK(r.bot.sonar().read(d).value().range_mm == (raw * 173400u + 500000u) / 1000000u);  // x 0.1734
  }
}

TEST_CASE("odometry that does not move while driven counts as a stall", "[psos][client][backend]") {
  rig r;
  r.connect();
  REQUIRE(r.bot.motor().set_velocity({250, 0}) == core::status::ok);
  for (int i = 0; i < 4; ++i) r.reply(test::sip_bytes());
  CHECK_FALSE(r.c.odometry_stalled());
  r.reply(test::sip_bytes());
  CHECK(r.c.odometry_stalled());
  CHECK(r.c.stats().odometry_stalls == 1);
  const auto b = r.bot.bump().read();
  REQUIRE(b.ok());
  CHECK(b.value().left);
  CHECK(b.value().right);
  REQUIRE(r.bot.motor().stop() == core::status::ok);  // a stop is not "driven"
  r.reply(test::sip_bytes());
  CHECK_FALSE(r.c.odometry_stalled());
}

TEST_CASE("the robot ends the session on CLOSE: the client reopens the connection and reconnects",
          "[psos][client]") {
  rig r;
  r.wire.reopenable = true;
  r.c.start();
  (void)r.take();
  r.reply(test::sip_bytes());  // a SIP answers SYNC0: the robot is still open
  CHECK(r.c.state() == link_state::closing_stale);
  CHECK(count_type(r.take(), 2) == 1);  // CLOSE
  // MobileSim/AMRISim end the session on CLOSE: this connection is dead.
  CHECK(r.wire.reopens == 1);
  CHECK(r.c.stats().reopens == 1);
  r.step(300);
  CHECK(r.types() == std::vector<std::uint8_t>{0});  // SYNC0 on the new connection
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("MobileSim", "Pioneer", "pion1x"));
  r.reply(test::sip_bytes());
  CHECK(r.c.connected());
}

TEST_CASE("a sync round with no answer reopens a stream that can", "[psos][client]") {
  rig r;
  r.wire.reopenable = true;
  r.c.start();
  for (int i = 0; i < 3; ++i) r.step(500);  // SYNC0 and two resends unanswered
  CHECK(r.wire.reopens == 1);
  CHECK(r.c.stats().sync_attempts == 2);
}

TEST_CASE("a link lost to the stream failing says so, a silent one says no SIP", "[psos][client]") {
  rig r;
  r.connect();
  r.wire.closed = true;  // the peer hung up
  r.step(1);
  REQUIRE(r.c.lost());
  CHECK(r.c.lost_by_stream());
  r.wire.closed = false;
  r.reply(test::bytes_of(pulse()));
  r.reply(test::bytes_of(open()));
  r.reply(test::sync2_reply("a", "Pioneer", "psos1m"));
  r.reply(test::sip_bytes());
  REQUIRE(r.c.connected());
  r.step(1000);  // silent
  REQUIRE(r.c.lost());
  CHECK_FALSE(r.c.lost_by_stream());
}
