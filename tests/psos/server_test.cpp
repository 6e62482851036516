// The simulator as a PSOS robot: handshake, SIP cadence and content,
// command execution and clamping, the watchdog, CLOSE, lock-step, and the
// ARIA client sequence of psos-protocol.md §8 replayed against it.
#include <catch2/catch.hpp>

#include <cmath>

#include "fakes/fake_hal.hpp"
#include "psos_test_util.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/sim/paced_stream.hpp"
#include "rprime/sim/psos_server.hpp"
#include "sim_fixture.hpp"

using namespace rprime;
using namespace rprime::psos;
using bytes = std::vector<std::uint8_t>;

namespace {

struct srv_rig : test::wire_rig {
  std::unique_ptr<sim::simulator> sim = test::make_room_sim();
  sim::psos_server srv;

  explicit srv_rig(sim::psos_server_config cfg = {}) : wire_rig(0), srv(wire, *sim, clock, std::move(cfg)) {}

  void send(const frame& f) {
    wire.push(test::bytes_of(f));
    srv.poll();
  }
  void run(hal::millis ms, hal::millis step = 10) {
    for (hal::millis t = 0; t < ms; t += step) {
      clock.advance(step);
      srv.poll();
    }
  }
  std::vector<sip> sips() {
    std::vector<sip> out;
    for (const auto& p : take()) {
      if (!is_sip_type(p.type)) continue;
      sip s;
      REQUIRE(decode_sip(packet_view{p.type, p.data.data(), p.data.size()}, pioneer1, s) == core::status::ok);
      out.push_back(s);
    }
    return out;
  }
  void open_session() {
    send(pulse());
    send(open());
    send(close());
    send(encode_int(command::open, 1).value());
    REQUIRE(srv.state() == sim::psos_server_state::open);
    (void)take();
  }
  // A client's whole handshake (sync 0, 1, 2, OPEN) arriving in one read.
  void connect_in_one_read() {
    for (const frame& f : {pulse(), open(), close(), open()}) wire.push(test::bytes_of(f));
    srv.poll();
  }
};

}  // namespace

TEST_CASE("server: sync echoes, SYNC2 identity, restart on out-of-order", "[psos][server]") {
  srv_rig r;
  r.send(pulse());
  CHECK(r.wire.sent == bytes{0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00});
  r.wire.sent.clear();
  r.send(open());
  CHECK(r.wire.sent == bytes{0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01});
  r.wire.sent.clear();
  r.send(close());
  auto p = r.take();
  REQUIRE(p.size() == 1);
  CHECK(p[0].type == 2);
  const std::string ident(p[0].data.begin(), p[0].data.end());
  CHECK(ident == std::string("rprime-sim\0Pioneer\0psos1m\0", 26));

  // Out of order: SYNC2 while waiting for SYNC1 gets nothing and restarts.
  srv_rig q;
  q.send(pulse());
  (void)q.take();
  q.send(close());
  CHECK(q.take().empty());
  CHECK(q.srv.stats().sync_restarts == 1);
  q.send(open());  // SYNC1 now is out of order too (expects SYNC0)
  CHECK(q.take().empty());
  CHECK(q.srv.state() == sim::psos_server_state::wait);
}

TEST_CASE("server: junk and a bad checksum are skipped, no SIPs before OPEN", "[psos][server]") {
  srv_rig r;
  r.wire.push({'W', 'M', 'S', '2', '\r'});
  bytes bad = test::bytes_of(pulse());
  bad.back() ^= 1;
  r.wire.push(bad);
  r.send(pulse());
  CHECK(r.take().size() == 1);
  CHECK(r.srv.rx_stats().junk_bytes == 5);
  CHECK(r.srv.rx_stats().bad_checksum == 1);
  r.run(1000);
  CHECK(r.take().empty());
}

TEST_CASE("server: a SIP every 100 ms with 3 new readings in firing order", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.run(1000);
  const auto s = r.sips();
  REQUIRE(s.size() >= 10);
  REQUIRE(s.size() <= 11);
  std::vector<int> discs;
  for (const auto& x : s) {
    CHECK(x.type == sip_stopped);
    CHECK(x.reading_count == 3);
    CHECK(x.battery_dv == 130);
    for (int i = 0; i < x.reading_count; ++i) discs.push_back(x.readings[i].disc);
  }
  for (std::size_t i = 1; i < discs.size(); ++i) CHECK(discs[i] == (discs[i - 1] + 1) % 7);
  // Disc 3 looks ahead at the wall 5 m away (minus the disc's 130 mm
  // offset); the sonar model caps at 5000 mm.
  for (const auto& x : s) {
    for (int i = 0; i < x.reading_count; ++i) {
      if (x.readings[i].disc == 3) CHECK(x.readings[i].range_mm > 4000);
    }
  }
}

TEST_CASE("server: VEL/RVEL move the robot, clamped, wheel speeds and pose in SIPs", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(vel(1000));
  CHECK(r.srv.setpoint().v_mm_s == 400);
  r.send(rvel(-300));
  CHECK(r.srv.setpoint().omega_deg_s == -100);
  r.send(rvel(0));
  r.send(vel(200));
  r.run(1000);
  auto s = r.sips();
  REQUIRE(!s.empty());
  CHECK(s.back().type == sip_moving);
  CHECK(std::abs(s.back().left_mm_s - 200) <= 3);
  CHECK(std::abs(s.back().right_mm_s - 200) <= 3);
  CHECK(std::abs(s.back().x_mm - 200) <= 25);  // ~1 s at 200 mm/s, odometry from OPEN
  CHECK(std::abs(s.back().y_mm) <= 2);

  r.send(setv(100));
  CHECK(r.srv.setpoint().v_mm_s == 100);
  r.send(vel(300));
  CHECK(r.srv.setpoint().v_mm_s == 100);
  r.send(setrv(30));
  r.send(rvel(-90));
  CHECK(r.srv.setpoint().omega_deg_s == -30);
  r.send(vel(0));
  r.send(rvel(0));
  r.run(200);
  r.send(seto());
  (void)r.take();
  r.run(100);
  s = r.sips();
  REQUIRE(!s.empty());
  CHECK(s.back().x_raw == 0);
  CHECK(s.back().th_raw == 0);
}

TEST_CASE("server: rotation gives R,L = v +- omega x 300 mm", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(rvel(60));
  r.run(500);
  auto s = r.sips();
  REQUIRE(!s.empty());
  const double omega = 60.0 * 3.14159265358979 / 180.0;
  CHECK(std::abs(s.back().right_mm_s - omega * 300) <= 4);
  CHECK(std::abs(s.back().left_mm_s + omega * 300) <= 4);
  CHECK(s.back().th_raw > 0);  // CCW
}

TEST_CASE("server: HEAD and DHEAD servo to the heading, VEL2 drives the wheels", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(head(-45));
  r.run(3000, 20);  // feed the watchdog below 2 s with a PULSE
  r.send(pulse());
  auto s = r.sips();
  REQUIRE(!s.empty());
  CHECK(std::abs(s.back().th_raw - (1024 - 128)) <= 4);  // -45 deg = 896 units
  r.send(dhead(90));
  r.run(1900, 20);
  s = r.sips();
  CHECK(std::abs(s.back().th_raw - 128) <= 4);  // +45 deg

  r.send(vel2(25, 25));  // 100 mm/s each wheel
  CHECK(r.srv.setpoint().v_mm_s == 100);
  CHECK(r.srv.setpoint().omega_deg_s == 0);
  r.send(vel2(-25, 25));
  CHECK(r.srv.setpoint().v_mm_s == 0);
  CHECK(r.srv.setpoint().omega_deg_s == 19);  // 200/600 rad/s
  r.send(vel2(1, -1));
  CHECK(r.srv.setpoint().omega_deg_s == -1);
}

TEST_CASE("server: watchdog stops after 2 s, PULSE does not restart, motion does", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(vel(200));
  r.run(1990);
  CHECK_FALSE(r.srv.watchdog_stopped());
  r.run(10);
  CHECK(r.srv.watchdog_stopped());
  CHECK(r.srv.stats().watchdog_stops == 1);
  CHECK(r.sim->commanded().v_mm_s == 0);
  (void)r.take();
  r.send(pulse());
  r.run(300, 10);
  r.send(pulse());
  auto s = r.sips();
  REQUIRE(!s.empty());
  CHECK(s.back().type == sip_stopped);  // a reconnecting client sees 0x32
  CHECK(r.sim->commanded().v_mm_s == 0);
  r.send(vel(150));
  CHECK_FALSE(r.srv.watchdog_stopped());
  CHECK(r.sim->commanded().v_mm_s == 150);
  CHECK(r.sim->commanded().omega_deg_s == 0);
}

TEST_CASE("server: CLOSE stops and returns to the wait state", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(vel(200));
  r.send(encode_int(command::close, 1).value());
  CHECK(r.srv.state() == sim::psos_server_state::wait);
  CHECK(r.sim->commanded().v_mm_s == 0);
  (void)r.take();
  r.run(500);
  CHECK(r.take().empty());
  r.send(pulse());  // a new handshake works
  CHECK(r.take().size() == 1);
}

TEST_CASE("server: POLLING sets the firing order, empty turns sonar off", "[psos][server]") {
  srv_rig r;
  r.open_session();
  r.send(polling(nullptr, 0).value());
  r.run(300);
  for (const auto& s : r.sips()) CHECK(s.reading_count == 0);
  const std::uint8_t order[] = {4, 5};  // 1-based: discs 3 and 4
  r.send(polling(order, 2).value());
  r.run(300);
  std::vector<int> discs;
  for (const auto& s : r.sips())
    for (int i = 0; i < s.reading_count; ++i) discs.push_back(s.readings[i].disc);
  REQUIRE(discs.size() >= 4);
  CHECK(discs[0] == 3);
  CHECK(discs[1] == 4);
  CHECK(discs[2] == 3);
  const std::uint8_t zero_based[] = {0, 6};
  r.send(polling(zero_based, 2).value());
  r.run(100);
  auto s = r.sips();
  REQUIRE(!s.empty());
  CHECK(s.back().readings[0].disc == 0);
}

TEST_CASE("server: lock-step advances one period per motion command", "[psos][server]") {
  sim::psos_server_config cfg;
  cfg.lockstep = true;
  srv_rig r(cfg);
  r.connect_in_one_read();
  CHECK(r.sips().size() == 1);  // the first SIP at once, no step
  r.srv.poll();
  CHECK(r.sips().empty());  // waits for the client
  const std::uint64_t t0 = r.sim->time_ms();
  for (int i = 0; i < 50; ++i) {
    r.wire.push(test::bytes_of(vel(300)));
    r.wire.push(test::bytes_of(rvel(0)));
    r.srv.poll();
  }
  CHECK(r.sips().size() == 50);
  CHECK(r.sim->time_ms() - t0 == 5000);  // 50 x 100 ms, with no clock time passing
  CHECK(r.srv.stats().steps == 50);
  r.clock.advance(100);  // idle: a step anyway, so the link stays up
  r.srv.poll();
  CHECK(r.sips().size() == 1);
}

TEST_CASE("server: lock-step waits for the RVEL that ends a VEL + RVEL pair", "[psos][server]") {
  // A client on a byte-at-a-time link (a UART) delivers VEL and its RVEL
  // in separate reads: one cycle, not two.
  sim::psos_server_config cfg;
  cfg.lockstep = true;
  srv_rig r(cfg);
  r.connect_in_one_read();
  REQUIRE(r.sips().size() == 1);
  const std::uint64_t t0 = r.sim->time_ms();
  for (int i = 0; i < 20; ++i) {
    r.wire.push(test::bytes_of(vel(300)));
    r.srv.poll();
    CHECK(r.sips().empty());  // the VEL alone does not end the cycle
    r.wire.push(test::bytes_of(rvel(10)));
    r.srv.poll();
    CHECK(r.sips().size() == 1);
  }
  CHECK(r.srv.stats().steps == 20);
  CHECK(r.sim->time_ms() - t0 == 2000);
  CHECK(r.srv.stats().motion_commands == 40);
  r.wire.push(test::bytes_of(vel(300)));  // a VEL with no RVEL: the idle rule ends the cycle
  r.srv.poll();
  CHECK(r.sips().empty());
  r.clock.advance(100);
  r.srv.poll();
  CHECK(r.sips().size() == 1);
}

TEST_CASE("server: counts the latency from a SIP to the command answering it", "[psos][server]") {
  sim::psos_server_config cfg;
  cfg.lockstep = true;
  srv_rig r(cfg);
  r.connect_in_one_read();
  REQUIRE(r.sips().size() == 1);
  r.clock.advance(7);
  r.send(vel(100));  // half of the answer: no latency yet
  CHECK(r.srv.stats().answered_sips == 0);
  r.clock.advance(2);
  r.send(rvel(0));
  CHECK(r.srv.stats().answered_sips == 1);
  CHECK(r.srv.stats().latency_ms_max == 9);
  r.clock.advance(3);
  r.send(rvel(0));  // answers the SIP the RVEL above stepped to
  r.clock.advance(50);
  r.send(rvel(0));
  CHECK(r.srv.stats().answered_sips == 3);
  CHECK(r.srv.stats().latency_ms_sum == 9 + 3 + 50);
  CHECK(r.srv.stats().latency_ms_max == 50);
}

TEST_CASE("server: the ARIA client sequence of §8, end to end", "[psos][server][aria]") {
  srv_rig r;
  std::size_t sips = 0;
  auto at = [&](hal::millis ms) {  // run to `ms` in 10 ms polls, counting SIPs
    while (r.clock.now_ms() < ms) {
      r.clock.advance(10);
      r.srv.poll();
    }
    for (const auto& p : r.take()) sips += is_sip_type(p.type) ? 1 : 0;
  };
  auto tx = [&](const frame& f) { r.wire.push(test::bytes_of(f)); };

  r.wire.push({'W', 'M', 'S', '2', '\r'});
  tx(pulse());
  r.srv.poll();
  CHECK(test::packets_in(r.wire.sent).at(0).type == 0);
  r.wire.sent.clear();
  at(70);
  tx(open());
  r.srv.poll();
  CHECK(test::packets_in(r.wire.sent).at(0).type == 1);
  r.wire.sent.clear();
  at(140);
  tx(close());
  r.srv.poll();
  auto id = test::packets_in(r.wire.sent);
  REQUIRE(id.size() == 1);
  CHECK(std::string(reinterpret_cast<const char*>(id[0].data.data())) == "rprime-sim");
  r.wire.sent.clear();
  at(210);
  tx(encode_int(command::open, 1).value());
  for (int i = 0; i < 7; ++i) {  // CONFIG every 200 ms during ARIA's 1 s wait
    tx(encode_int(command::config, 1).value());
    at(210 + 200 * static_cast<hal::millis>(i + 1));
  }
  tx(encode_int(command::battery_info, 1).value());
  tx(setv(400));
  tx(setrv(100));
  tx(encode_int(command::enable, 1).value());
  at(1700);
  CHECK(r.srv.state() == sim::psos_server_state::open);
  // VEL/RVEL resent every 500 ms for 3 s.
  for (hal::millis t = 1700; t < 4700; t += 500) {
    tx(vel(250));
    tx(rvel(0));
    at(t + 500);
  }
  CHECK(r.sim->commanded().v_mm_s == 250);
  // HEAD -45 resent every 100 ms (negative in the 1B form) for 2 s.
  tx(vel(0));
  for (hal::millis t = 4700; t < 6700; t += 100) {
    tx(head(-45));
    at(t + 100);
  }
  // Disconnect: ENABLE 0, CLOSE int 1.
  tx(encode_int(command::enable, 0).value());
  tx(encode_int(command::close, 1).value());
  r.srv.poll();
  at(7200);

  CHECK(r.srv.state() == sim::psos_server_state::wait);
  CHECK(r.srv.stats().opens == 1);
  CHECK(r.srv.stats().closes == 1);
  CHECK(r.srv.stats().watchdog_stops == 0);
  CHECK(r.srv.stats().bad_args == 0);
  CHECK(r.srv.stats().ignored >= 10);  // CONFIG x7, 62, ENABLE x2
  // SIPs throughout the open session: 210 .. 6700 ms = ~65 cycles.
  CHECK(sips >= 63);
  CHECK(sips <= 67);
  CHECK(r.sim->commanded().v_mm_s == 0);
  // The heading servo reached -45 deg (relative to OPEN).
  const double th = r.sim->get_pose().theta_rad * 180.0 / 3.14159265358979;
  CHECK(std::abs(th + 45.0) < 2.0);
}

TEST_CASE("client and server in-process: connect, drive, sonar, restart a stale session", "[psos][server][client]") {
  fakes::manual_clock clock{0};
  test::duplex pipe;
  auto sim = test::make_room_sim();
  sim::psos_server srv(pipe.a, *sim, clock);
  auto bot = std::make_unique<psos::robot>(pipe.b, clock);
  bot->link().start();
  for (int i = 0; i < 100 && !bot->link().connected(); ++i) {
    clock.advance(10);
    srv.poll();
    (void)bot->link().poll();
  }
  REQUIRE(bot->link().connected());
  CHECK(std::string(bot->link().robot_subclass()) == "psos1m");
  REQUIRE(bot->motor().set_velocity({300, 0}) == core::status::ok);
  for (int i = 0; i < 300; ++i) {  // 3 s
    clock.advance(10);
    srv.poll();
    (void)bot->link().poll();
  }
  CHECK(bot->link().connected());  // PULSEs kept the watchdog fed
  CHECK(srv.stats().watchdog_stops == 0);
  CHECK(bot->link().latest_sip().moving());
  CHECK(bot->link().latest_sip().x_mm > 700);
  int valid = 0;
  for (std::uint8_t d = 0; d < 7; ++d) valid += bot->sonar().read(d).value().valid ? 1 : 0;
  CHECK(valid == 7);

  // A new client while the robot is open and moving: it sees SIPs during
  // sync, CLOSEs the old session and connects.
  bot = std::make_unique<psos::robot>(pipe.b, clock);
  bot->link().start();
  for (int i = 0; i < 300 && !bot->link().connected(); ++i) {
    clock.advance(10);
    srv.poll();
    (void)bot->link().poll();
  }
  REQUIRE(bot->link().connected());
  CHECK(bot->link().stats().still_open == 1);
  CHECK(srv.stats().opens == 2);
  CHECK(sim->commanded().v_mm_s == 0);
}

TEST_CASE("paced_stream limits writes to baud/10 bytes per second with a FIFO burst", "[psos][server]") {
  fakes::manual_clock clock{0};
  fakes::fake_byte_stream inner;
  sim::paced_stream paced(inner, clock, 9600);
  std::uint8_t buf[200]{};
  CHECK(paced.write(buf, 200).value() == 0);  // no credit yet
  clock.advance(10);
  CHECK(paced.write(buf, 200).value() == 9);  // 9.6 bytes per 10 ms
  clock.advance(10);
  CHECK(paced.write(buf, 200).value() == 10);  // the 0.6 carried over
  clock.advance(5000);
  CHECK(paced.write(buf, 200).value() == 16);  // idle: only a FIFO's worth
  std::size_t total = 0;
  for (int ms = 0; ms < 1000; ++ms) {
    clock.advance(1);
    total += paced.write(buf, 200).value();
  }
  CHECK(total == 960);  // one second at 9600 8N1
  CHECK(inner.sent.size() == 9 + 10 + 16 + 960);
}

TEST_CASE("watchdog end to end: a silent client's robot stops, a new command restarts it", "[psos][server][client]") {
  fakes::manual_clock clock{0};
  test::duplex pipe;
  auto sim = test::make_room_sim();
  sim::psos_server srv(pipe.a, *sim, clock);
  psos::robot bot(pipe.b, clock);
  bot.link().start();
  for (int i = 0; i < 100 && !bot.link().connected(); ++i) {
    clock.advance(10);
    srv.poll();
    (void)bot.link().poll();
  }
  REQUIRE(bot.link().connected());
  REQUIRE(bot.motor().set_velocity({300, 0}) == core::status::ok);
  for (int i = 0; i < 50; ++i) {
    clock.advance(10);
    srv.poll();
  }
  CHECK(sim->commanded().v_mm_s == 300);
  // The client process hangs: nothing is sent for 2 s.
  for (int i = 0; i < 200; ++i) {
    clock.advance(10);
    srv.poll();
  }
  CHECK(srv.watchdog_stopped());
  CHECK(sim->commanded().v_mm_s == 0);
  CHECK(sim->wheels().left_mm_s == 0.0);
  // It wakes up: the queued SIPs are stale but valid; PULSEs alone keep it stopped.
  for (int i = 0; i < 100; ++i) {
    clock.advance(10);
    srv.poll();
    (void)bot.link().poll();
  }
  CHECK(bot.link().connected());
  CHECK_FALSE(bot.link().latest_sip().moving());
  CHECK(sim->commanded().v_mm_s == 0);
  REQUIRE(bot.motor().set_velocity({300, 0}) == core::status::ok);
  srv.poll();
  CHECK(sim->commanded().v_mm_s == 300);
  CHECK_FALSE(srv.watchdog_stopped());
}
