// Real SocketCAN on vcan: kernel round trips, filters, error frames, a
// missing interface, interface down/up (also under the running controller), the controller against
// `rprime-sim --can` for 200+ steps, and killing the simulator. Each test
// exits 77 (skipped, with the reason) where the kernel has no CAN.
#include "vcan_util.hpp"

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "rprime/can/robot.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/posix/steady_clock.hpp"

using namespace rprime;
using namespace rprime::can;
using vcan_test::iface;

namespace {

// Receives until `want` frames arrived or 1 s passed.
std::vector<hal::can_frame> receive(socketcan_port& p, std::size_t want, int max_ms = 1000) {
  std::vector<hal::can_frame> out;
  core::fixed_ring<hal::can_frame, 64> rx;
  posix::steady_clock clock;
  const hal::millis start = clock.now_ms();
  while (out.size() < want && hal::elapsed_ms(start, clock.now_ms()) < static_cast<hal::millis>(max_ms)) {
    const auto got = p.poll(rx, 20);
    REQUIRE(got.ok());
    hal::can_frame f;
    while (rx.pop(f)) out.push_back(f);
  }
  return out;
}

void drain(socketcan_port& p) { (void)receive(p, 1000, 50); }

bool same(const hal::can_frame& a, const hal::can_frame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.extended != b.extended || a.error != b.error) return false;
  for (int i = 0; i < a.dlc; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

std::vector<hal::can_frame> every_message() {
  std::vector<hal::can_frame> v;
  stop_msg s;
  s.reason = stop_reason::link_lost;
  v.push_back(encode(s).value());
  v.push_back(encode(velocity_command(-321, 77, 9)).value());
  for (std::uint8_t part = 0; part < 3; ++part) {
    sonar_msg m;
    m.part = part;
    m.cycle = 200;
    m.valid_bits = 1;
    m.range_mm[0] = static_cast<std::uint16_t>(4000 + part);
    v.push_back(encode(m).value());
  }
  bump_msg b;
  b.bump_left = true;
  v.push_back(encode(b).value());
  v.push_back(encode_robot_status(status_msg{1, 1, 2, 3, 4}).value());
  v.push_back(encode_controller_status(status_msg{5, 1, 6, 7, 8}).value());
  return v;
}

bool run_ip(const std::string& args) { return std::system(("ip " + args + " 2>/dev/null").c_str()) == 0; }

std::vector<std::string> sim_args(const std::string& trace, const char* extra = nullptr) {
  std::vector<std::string> a{RPRIME_SIM_EXE, "--world", "corridor", "--seed", "4", "--can", iface(),
                             "--can-trace", trace};
  if (extra != nullptr) a.emplace_back(extra);
  return a;
}

}  // namespace

TEST_CASE("every message of the set round-trips through the kernel unchanged") {
  vcan_test::require_can(iface());
  socketcan_port tx, rx;
  REQUIRE(tx.open(iface(), nullptr, 0) == core::status::ok);
  REQUIRE(rx.open(iface(), nullptr, 0) == core::status::ok);
  drain(rx);
  auto frames = every_message();
  hal::can_frame ext;
  ext.id = 0x1ABCDE01;
  ext.extended = true;
  ext.dlc = 3;
  ext.data[0] = 0xAA;
  frames.push_back(ext);
  for (const auto& f : frames) REQUIRE(tx.send(f) == core::status::ok);
  const auto got = receive(rx, frames.size());
  REQUIRE(got.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    INFO("frame " << i << " id 0x" << std::hex << frames[i].id);
    CHECK(same(got[i], frames[i]));
  }
  // Own frames do not come back to the sender.
  CHECK(receive(tx, 1, 100).empty());
}

TEST_CASE("kernel filters pass only the ids each node receives") {
  vcan_test::require_can(iface());
  socketcan_port tx, ctrl, robot;
  REQUIRE(tx.open(iface(), nullptr, 0) == core::status::ok);
  REQUIRE(ctrl.open_as(node::controller, iface()) == core::status::ok);
  REQUIRE(robot.open_as(node::robot, iface()) == core::status::ok);
  drain(ctrl);
  drain(robot);
  hal::can_frame unknown;
  unknown.id = 0x123;
  unknown.dlc = 2;
  hal::can_frame ext = encode(bump_msg{}).value();
  ext.extended = true;  // the same number as a 29-bit id is not ours
  for (const auto& f : every_message()) REQUIRE(tx.send(f) == core::status::ok);
  REQUIRE(tx.send(unknown) == core::status::ok);
  REQUIRE(tx.send(ext) == core::status::ok);
  const auto c = receive(ctrl, 100, 300);
  const auto r = receive(robot, 100, 300);
  std::vector<std::uint32_t> cid, rid;
  for (const auto& f : c) cid.push_back(f.id);
  for (const auto& f : r) rid.push_back(f.id);
  CHECK(cid == std::vector<std::uint32_t>{id::sonar_a, id::sonar_b, id::sonar_c, id::bump, id::robot_status});
  CHECK(rid == std::vector<std::uint32_t>{id::stop, id::motor_cmd, id::controller_status});
}

TEST_CASE("error frames arrive as bus errors: counted, bus-off noted, nothing driven") {
  vcan_test::require_can(iface());
  socketcan_port tx, port;
  REQUIRE(tx.open(iface(), nullptr, 0) == core::status::ok);
  REQUIRE(port.open_as(node::controller, iface()) == core::status::ok);
  drain(port);
  posix::steady_clock clock;
  can::robot link(port, clock);
  hal::can_frame e;
  e.error = true;
  e.id = error_class::bus_off;
  e.dlc = 8;
  hal::can_frame e2 = e;
  e2.id = error_class::controller | error_class::protocol;
  REQUIRE(tx.send(e) == core::status::ok);
  REQUIRE(tx.send(e2) == core::status::ok);
  for (int k = 0; k < 20 && link.stats().rx.error_frames < 2; ++k) REQUIRE(link.receive(20) == core::status::ok);
  CHECK(link.stats().rx.error_frames == 2);
  CHECK(link.stats().rx.bus_off == 1);
  CHECK(port.bus_off_frames() == 1);
  CHECK_FALSE(link.link_up());
  CHECK(link.stats().motor_frames == 0);
}

TEST_CASE("a missing or non-CAN interface gives a clear error") {
  vcan_test::require_can(iface());
  socketcan_port p;
  CHECK(p.open("rpnone0", nullptr, 0) == core::status::not_found);
  CHECK(std::string(p.error_message()) == "rpnone0: no such CAN interface");
  CHECK(p.open("lo", nullptr, 0) == core::status::not_found);
  CHECK(std::string(p.error_message()) == "lo: not a CAN interface");
  CHECK_FALSE(p.is_open());
  hal::can_frame f;
  CHECK(p.send(f) == core::status::io_error);
}

TEST_CASE("interface down and up: bus errors while down, traffic again when up") {
  vcan_test::require_can(iface());
  const std::string dev = "rpvcan" + std::to_string(::getpid() % 10000);
  if (!run_ip("link add dev " + dev + " type vcan") || !run_ip("link set up " + dev)) {
    std::printf("SKIP: cannot create a vcan interface (needs root and the vcan module)\n");
    std::_Exit(77);
  }
  struct cleanup {
    std::string d;
    explicit cleanup(std::string dev_name) : d(std::move(dev_name)) {}
    ~cleanup() { run_ip("link del " + d); }
    cleanup(const cleanup&) = delete;  // would delete the link twice
    cleanup& operator=(const cleanup&) = delete;
  } del{dev};
  socketcan_port a, b;
  REQUIRE(a.open(dev.c_str(), nullptr, 0) == core::status::ok);
  REQUIRE(b.open(dev.c_str(), nullptr, 0) == core::status::ok);
  const hal::can_frame f = encode(velocity_command(1, 2, 3)).value();
  REQUIRE(a.send(f) == core::status::ok);
  REQUIRE(receive(b, 1).size() == 1);

  REQUIRE(run_ip("link set down " + dev));
  CHECK(a.send(f) == core::status::bus_error);
  CHECK(std::string(a.error_message()).find("interface is down") != std::string::npos);
  core::fixed_ring<hal::can_frame, 8> rx;
  CHECK(b.poll(rx, 50).error() == core::status::bus_error);  // the kernel reports ENETDOWN once
  CHECK(b.down_events() >= 1);

  REQUIRE(run_ip("link set up " + dev));
  REQUIRE(a.send(f) == core::status::ok);
  const auto got = receive(b, 1);
  REQUIRE(got.size() == 1);
  CHECK(same(got[0], f));
}

#ifdef RPRIME_SIM_EXE
TEST_CASE("the controller drives rprime-sim --can for 200+ control steps") {
  vcan_test::require_can(iface());
  const std::string trace = vcan_test::temp_path("trace") + ".csv";
  socketcan_port port;
  REQUIRE(port.open_as(node::controller, iface()) == core::status::ok);
  vcan_test::child sim;
  sim.spawn(sim_args(trace), trace + ".log");

  posix::steady_clock clock;
  can::robot link(port, clock);
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, link.sonar(), link.bump(), link.motor(), clock);
  std::map<unsigned, std::array<unsigned, 7>> seen;  // cycle -> ranges, as the controller got them
  int steps = 0;
  std::uint32_t losses_at_first_step = 0;
  const hal::millis start = clock.now_ms();
  while (steps < 210 && hal::elapsed_ms(start, clock.now_ms()) < 60000) {
    const auto c = link.wait_sensors(300);
    if (!c.ok()) continue;
    if (loop.tick_learn() == core::status::ok && loop.last().stepped) {
      if (steps == 0) losses_at_first_step = link.stats().link_losses;
      ++steps;
      std::array<unsigned, 7> r{};
      for (std::size_t i = 0; i < 7; ++i) r[i] = link.sensors().range_mm[i];
      seen[c.value()] = r;
    }
  }
  CHECK(sim.stop() == 0);
  INFO(sim.output());
  REQUIRE(steps >= 200);
  CHECK(link.stats().link_losses == losses_at_first_step);
  CHECK(link.stats().sensor_sets >= 200);
  CHECK(link.stats().rx.rejected() == 0);
  CHECK(link.stats().motor_frames >= 200);

  // The robot moved, and the ranges the controller got are the ones the
  // simulator published for those cycles.
  const auto rows = vcan_test::read_trace(trace);
  REQUIRE(rows.size() >= 200);
  double path = 0, turn = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    path += std::hypot(rows[i].x - rows[i - 1].x, rows[i].y - rows[i - 1].y);
    turn += std::abs(std::remainder(rows[i].theta - rows[i - 1].theta, 2 * M_PI));
  }
  INFO("path " << path << " mm, turned " << turn << " rad");
  CHECK(path + 200.0 * turn > 300.0);
  int matched = 0;
  for (std::size_t i = rows.size() > 250 ? rows.size() - 250 : 0; i < rows.size(); ++i) {
    const auto it = seen.find(rows[i].cycle);
    if (it == seen.end()) continue;
    bool eq = true;
    for (std::size_t k = 0; k < 7; ++k) eq = eq && it->second[k] == rows[i].range[k];
    matched += eq ? 1 : 0;
  }
  CHECK(matched >= 150);  // cycle counters wrap at 256: only the last lap is compared
  std::remove(trace.c_str());
  std::remove((trace + ".log").c_str());
}

TEST_CASE("killing the simulator: link lost and the stop sent within 300 ms") {
  vcan_test::require_can(iface());
  const std::string trace = vcan_test::temp_path("kill") + ".csv";
  socketcan_port port, monitor;
  REQUIRE(port.open_as(node::controller, iface()) == core::status::ok);
  REQUIRE(monitor.open_as(node::robot, iface()) == core::status::ok);  // sees what the controller sends
  vcan_test::child sim;
  sim.spawn(sim_args(trace), trace + ".log");
  posix::steady_clock clock;
  can::robot link(port, clock);
  int sets = 0;
  const hal::millis start = clock.now_ms();
  while (sets < 10 && hal::elapsed_ms(start, clock.now_ms()) < 20000) {
    if (link.wait_sensors(300).ok()) {
      ++sets;
      REQUIRE(link.motor().set_velocity({250, 0}) == core::status::ok);
    }
  }
  REQUIRE(sets == 10);
  drain(monitor);
  (void)link.receive(0);  // no backlog: what is queued is handled now, as a running controller would
  sim.kill_now();
  const hal::millis killed = clock.now_ms();
  while (link.link_up() && hal::elapsed_ms(killed, clock.now_ms()) < 2000) (void)link.wait_sensors(50);
  const hal::millis down = clock.now_ms();
  const hal::millis last_set = link.sensors_ms();  // the last set handled (some were in flight at the kill)
  REQUIRE_FALSE(link.link_up());
  const auto frames = receive(monitor, 100, 200);
  bool stop_seen = false;
  for (const auto& f : frames) {
    const auto d = decode(f);
    if (d.ok() && d.value().k == kind::stop) stop_seen = d.value().stop.reason == stop_reason::link_lost;
  }
  const hal::millis after_kill = hal::elapsed_ms(killed, down);
  const hal::millis after_last = hal::elapsed_ms(last_set, down);
  std::printf("link lost %u ms after the kill, %u ms after the last sensor set\n", after_kill, after_last);
  CHECK(stop_seen);
  CHECK(link.stats().link_losses == 1);
  CHECK(link.stats().stop_frames == 1);
  // The timeout runs from the last set handled, which left the simulator at
  // or before the kill. The slack is wake-up lateness of the emulated VM on
  // a loaded host (up to 50 ms seen; the timer itself is exact, see
  // can_link_test on a manual clock).
  CHECK(after_last >= 300);
  CHECK(after_last <= 380);
  CHECK(after_kill <= 380);
  std::remove(trace.c_str());
  std::remove((trace + ".log").c_str());
}
TEST_CASE("fault: vcan0 taken down for 1 s under the running controller: stop, no motion, link regained") {
  vcan_test::require_can(iface());
  const std::string dev = iface();
  const std::string trace = vcan_test::temp_path("down") + ".csv";
  socketcan_port port, monitor;
  REQUIRE(port.open_as(node::controller, dev.c_str()) == core::status::ok);
  REQUIRE(monitor.open_as(node::robot, dev.c_str()) == core::status::ok);  // sees what the controller sends
  vcan_test::child sim;
  sim.spawn(sim_args(trace), trace + ".log");
  struct bring_up {
    std::string d;
    explicit bring_up(std::string dev_name) : d(std::move(dev_name)) {}
    ~bring_up() { (void)run_ip("link set up " + d); }
    bring_up(const bring_up&) = delete;
    bring_up& operator=(const bring_up&) = delete;
  } up_again{dev};

  posix::steady_clock clock;
  can::robot link(port, clock);
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, link.sonar(), link.bump(), link.motor(), clock);
  hal::millis last_tick = clock.now_ms();
  // One control step per new sensor set; while none comes, a tick every
  // 100 ms on the host's timer (so the loop's own freshness rules act).
  const auto run_for = [&](hal::millis ms) {
    const hal::millis start = clock.now_ms();
    while (hal::elapsed_ms(start, clock.now_ms()) < ms) {
      const auto c = link.wait_sensors(20);
      if (c.ok() || hal::elapsed_ms(last_tick, clock.now_ms()) >= 100) {
        last_tick = clock.now_ms();
        (void)loop.tick_learn();
      }
    }
  };
  const hal::millis t0 = clock.now_ms();
  while (loop.counters().steps < 30 && hal::elapsed_ms(t0, clock.now_ms()) < 20000) run_for(100);
  REQUIRE(loop.counters().steps >= 30);
  REQUIRE(link.link_up());
  const auto losses0 = link.stats().link_losses;
  const auto ups0 = link.stats().link_ups;

  if (!run_ip("link set down " + dev)) {
    std::printf("SKIP: cannot take %s down (needs root)\n", dev.c_str());
    std::_Exit(77);
  }
  const hal::millis down_at = clock.now_ms();
  run_for(450);
  CHECK_FALSE(link.link_up());
  CHECK(link.stats().link_losses >= losses0 + 1);
  CHECK_FALSE(loop.driving());
  const auto motor_frames_lost = link.stats().motor_frames;
  const auto steps_lost = loop.counters().steps;
  run_for(550);  // 1 s down in all
  CHECK(link.stats().motor_frames == motor_frames_lost);  // nothing driven while down
  CHECK(loop.counters().steps == steps_lost);
  CHECK(link.stats().port_errors + link.stats().tx_failures > 0);  // the bus errors were seen
  REQUIRE(run_ip("link set up " + dev));
  const hal::millis up_at = clock.now_ms();
  core::fixed_ring<hal::can_frame, 64> mon_rx;
  (void)monitor.poll(mon_rx, 0);  // the ENETDOWN it was owed
  mon_rx.clear();
  run_for(3000);
  CHECK(link.link_up());
  CHECK(link.stats().link_ups - ups0 == link.stats().link_losses - losses0);  // every loss regained
  CHECK(loop.counters().steps >= steps_lost + 15);
  bool motion_seen = false;
  for (int i = 0; i < 25 && !motion_seen; ++i) {
    (void)monitor.poll(mon_rx, 20);
    hal::can_frame f;
    while (mon_rx.pop(f)) {
      const auto d = decode(f);
      motion_seen = motion_seen || (d.ok() && d.value().k == kind::motor_cmd);
    }
    (void)link.receive(0);
    (void)loop.tick_learn();
  }
  CHECK(motion_seen);
  CHECK(sim.stop() == 0);
  std::printf("vcan down/up: down %u ms; link losses %u, link ups %u, loop steps %u (%u after the up), silent ticks %u, "
              "link_down ticks %u, port errors %u, tx failures %u\n",
              hal::elapsed_ms(down_at, up_at), link.stats().link_losses - losses0, link.stats().link_ups - ups0,
              loop.counters().steps, loop.counters().steps - steps_lost, loop.counters().silent_ticks,
              loop.counters().link_down, link.stats().port_errors, link.stats().tx_failures);
  std::remove(trace.c_str());
  std::remove((trace + ".log").c_str());
}
#endif
