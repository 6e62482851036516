// The simulator as a CAN robot, on fake ports and a manual clock: what it
// publishes, what it executes, its watchdog and pacing, bad input, and the
// controller loop driving it through can::robot for 200+ steps.
#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "rprime/can/robot.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/sim/can_robot.hpp"
#include "rprime/sim/loader.hpp"

using namespace rprime;
using namespace rprime::can;

namespace {

sim::simulator make_sim(std::uint64_t seed = 1) {
  auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  return sim::simulator(w.value(), sim::robot_config{}, seed);
}

std::vector<message> decoded(const std::vector<hal::can_frame>& frames, kind k) {
  std::vector<message> out;
  for (const auto& f : frames) {
    const auto d = decode(f);
    REQUIRE(d.ok());
    if (d.value().k == k) out.push_back(d.value());
  }
  return out;
}

struct robot_rig {
  fakes::manual_clock clock{0};
  fakes::fake_can_port port;
  sim::simulator sim = make_sim();
  sim::can_robot robot;
  explicit robot_rig(sim::can_robot_config cfg = {}) : robot(sim, port, clock, cfg) {}
  void send(const motor_cmd_msg& m) { port.incoming.push_back(encode(m).value()); }
};

}  // namespace

TEST_CASE("start() publishes one full cycle with the scan's ranges and a status") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  REQUIRE(r.port.sent.size() == 5);
  const auto sonar = decoded(r.port.sent, kind::sonar);
  REQUIRE(sonar.size() == 3);
  const sim::sonar_scan& scan = r.robot.last_scan();
  for (const auto& m : sonar) {
    CHECK(m.sonar.cycle == 0);
    for (std::uint8_t i = 0; i < m.sonar.count(); ++i) {
      const std::uint8_t disc = static_cast<std::uint8_t>(m.sonar.first_disc() + i);
      CHECK(m.sonar.range_mm[i] == scan.range_mm[disc]);
      CHECK(((m.sonar.valid_bits >> i) & 1) == ((scan.valid_mask >> disc) & 1));
    }
  }
  CHECK(decoded(r.port.sent, kind::bump).size() == 1);
  const auto st = decoded(r.port.sent, kind::robot_status);
  REQUIRE(st.size() == 1);
  CHECK(st[0].status.state == static_cast<std::uint8_t>(robot_state::idle));
  // Sensor frames first, in priority order of the set.
  CHECK(r.port.sent[0].id == id::sonar_a);
  CHECK(r.port.sent[3].id == id::bump);
}

TEST_CASE("real time: one cycle per period of the clock, world advanced by the robot's period") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  CHECK(r.robot.run(50) == core::status::timeout);
  r.clock.advance(99);
  CHECK(r.robot.run(50) == core::status::timeout);
  r.clock.advance(1);
  CHECK(r.robot.run(50) == core::status::ok);
  CHECK(r.robot.cycle() == 1);
  CHECK(r.sim.time_ms() == 100);
  CHECK(r.robot.stats().cycles == 2);
  CHECK(decoded(r.port.sent, kind::bump).back().bump.cycle == 1);
}

TEST_CASE("motor frames drive the simulated robot and stop frames stop it") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  r.send(velocity_command(200, -30, 0));
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded() == hal::velocity{200, -30});
  CHECK(r.robot.state() == robot_state::driving);
  motor_cmd_msg fine = velocity_command(0, 0, 0);
  fine.omega_cdeg_s = -1250;  // -12.5 deg/s rounds away from zero
  r.send(fine);
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded().omega_deg_s == -13);
  r.send(action_command(core::action::backward, 0));
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded() == r.sim.robot().actions.backward);
  r.send(velocity_command(5000, 0, 0));  // clamped by the robot
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded().v_mm_s == r.sim.robot().max_speed_mm_s);
  stop_msg s;
  r.port.incoming.push_back(encode(s).value());
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded() == hal::velocity{0, 0});
  CHECK(r.robot.state() == robot_state::stopped);
  CHECK(r.robot.stats().motor_frames == 4);
  CHECK(r.robot.stats().stop_frames == 1);
}

TEST_CASE("the watchdog stops the robot 500 ms after the last motor frame") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  r.send(velocity_command(250, 0, 0));
  REQUIRE(r.robot.poll(0) == core::status::ok);
  r.clock.advance(499);
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.robot.state() == robot_state::driving);
  CHECK(r.sim.commanded().v_mm_s == 250);
  r.clock.advance(1);
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.robot.state() == robot_state::watchdog_stop);
  CHECK(r.sim.commanded() == hal::velocity{0, 0});
  CHECK(r.robot.stats().watchdog_stops == 1);
  REQUIRE(r.robot.step_and_publish() == core::status::ok);
  const auto st = decoded(r.port.sent, kind::robot_status);
  CHECK(st.back().status.state == static_cast<std::uint8_t>(robot_state::watchdog_stop));
  CHECK(st.back().status.events == 1);
  // A new motor frame drives again.
  r.send(velocity_command(100, 0, 0));
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.robot.state() == robot_state::driving);
}

TEST_CASE("lock-step: a motor frame answering the cycle releases the next one at once") {
  sim::can_robot_config cfg;
  cfg.pacing = sim::can_pacing::lockstep;
  robot_rig r(cfg);
  REQUIRE(r.robot.start() == core::status::ok);
  CHECK(r.robot.run(10) == core::status::timeout);
  r.send(velocity_command(100, 0, 7));  // answers another cycle: not a release
  CHECK(r.robot.run(10) == core::status::timeout);
  r.send(velocity_command(100, 0, 0));
  CHECK(r.robot.run(10) == core::status::ok);
  CHECK(r.robot.cycle() == 1);
  CHECK(r.sim.time_ms() == 100);
  CHECK(r.clock.now_ms() == 0);
  // Unanswered, it still goes on at the period.
  r.clock.advance(100);
  CHECK(r.robot.run(10) == core::status::ok);
  CHECK(r.robot.cycle() == 2);
}

TEST_CASE("bad frames are counted and never drive the robot") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  hal::can_frame f = encode(velocity_command(300, 0, 0)).value();
  f.dlc = 6;
  r.port.incoming.push_back(f);  // wrong DLC
  f = encode(velocity_command(300, 0, 0)).value();
  f.data[0] = 5;
  r.port.incoming.push_back(f);  // bad mode
  f.id = 0x101;
  f.data[0] = 0;
  r.port.incoming.push_back(f);  // unknown id
  hal::can_frame e;
  e.error = true;
  e.id = error_class::bus_off;
  r.port.incoming.push_back(e);
  r.port.incoming.push_back(encode(sonar_msg{}).value());  // a robot frame
  REQUIRE(r.robot.poll(0) == core::status::ok);
  CHECK(r.sim.commanded() == hal::velocity{0, 0});
  CHECK(r.robot.state() == robot_state::idle);
  const auto& rx = r.robot.stats().rx;
  CHECK(rx.wrong_dlc == 1);
  CHECK(rx.bad_value == 1);
  CHECK(rx.unknown_id == 2);
  CHECK(rx.error_frames == 1);
  CHECK(rx.bus_off == 1);
  r.clock.advance(100);
  REQUIRE(r.robot.run(0) == core::status::ok);
  const auto st = decoded(r.port.sent, kind::robot_status);
  CHECK(st.back().status.rx_errors == 4);
  CHECK(st.back().status.bus_errors == 1);
}

TEST_CASE("port errors are reported, and the robot keeps its watchdog") {
  robot_rig r;
  REQUIRE(r.robot.start() == core::status::ok);
  r.send(velocity_command(250, 0, 0));
  REQUIRE(r.robot.poll(0) == core::status::ok);
  r.port.poll_reply = core::status::bus_error;  // interface down
  r.clock.advance(600);
  CHECK(r.robot.poll(0) == core::status::bus_error);
  CHECK(r.robot.state() == robot_state::watchdog_stop);
  CHECK(r.robot.stats().port_errors == 1);
  r.port.send_reply = core::status::bus_error;
  CHECK(r.robot.step_and_publish() == core::status::bus_error);
  CHECK(r.robot.stats().tx_failures == 5);
}

TEST_CASE("the controller loop drives the CAN robot through can::robot for 250 steps") {
  // One manual clock for both ends; the "bus" moves frames between the fakes.
  fakes::manual_clock clock{0};
  fakes::fake_can_port robot_port;
  fakes::fake_can_port ctrl_port;
  sim::simulator sim = make_sim(3);
  sim::can_robot robot(sim, robot_port, clock);
  can::robot link(ctrl_port, clock);
  core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, link.sonar(), link.bump(), link.motor(), clock);
  auto carry = [](fakes::fake_can_port& from, fakes::fake_can_port& to) {
    for (const auto& f : from.sent) to.incoming.push_back(f);
    from.sent.clear();
  };
  REQUIRE(robot.start() == core::status::ok);
  const sim::pose p0 = sim.get_pose();
  int stepped = 0;
  for (int k = 0; k < 250; ++k) {
    carry(robot_port, ctrl_port);
    REQUIRE(link.wait_sensors(0).ok());
    if (loop.tick_learn() == core::status::ok && loop.last().stepped) ++stepped;
    carry(ctrl_port, robot_port);
    clock.advance(100);
    REQUIRE(robot.run(0) == core::status::ok);
  }
  CHECK(stepped == 250);
  CHECK(link.link_up());
  CHECK(link.stats().sensor_sets == 250);
  CHECK(link.stats().link_losses == 0);
  CHECK(link.stats().rx.rejected() == 0);
  CHECK(robot.stats().motor_frames >= 250);
  CHECK(robot.stats().watchdog_stops == 0);
  CHECK(robot.stats().rx.rejected() == 0);
  // It moved: an untrained learner explores, so spins (no odometry) are
  // common, but forward/backward periods add 15..25 mm each.
  const sim::pose p1 = sim.get_pose();
  CHECK(sim.odometry_mm() > 250.0);
  CHECK(std::abs(p1.x_mm - p0.x_mm) + std::abs(p1.y_mm - p0.y_mm) + std::abs(p1.theta_rad - p0.theta_rad) > 0.1);
}
