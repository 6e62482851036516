// CAN fault injection, in-process and deterministic: the corridor
// simulator as a real-time can_robot -> (fake bus) -> can_fault_port ->
// can::robot + control loop, on one manual clock. The controller ticks
// on its own 100 ms timer (40 ms after each robot cycle). Each case injects
// one fault kind and checks that can::robot's counters account for every
// injected fault, that no motor_cmd that moves the robot goes out without
// a complete sensor set delivered within two cycles (the port's oracle),
// that the link is lost and regained around an interface outage, and that
// the robot is stopped. Counts are printed as "faults-table:" lines.
#include <catch2/catch.hpp>

#include <cstdio>

#include "can_fault_port.hpp"
#include "../fakes/fake_hal.hpp"
#include "psos_rig.hpp"
#include "rprime/can/robot.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/sim/can_robot.hpp"

using namespace rprime;
using faults::can_fault_config;
using faults::test::check_drives_again;

namespace {

struct can_rig {
  static constexpr hal::millis step_ms = 10;
  static constexpr hal::millis tick_ms = 100;
  static constexpr hal::millis tick_phase = 40;

  fakes::manual_clock clock{0};
  fakes::fake_can_port robot_port;
  fakes::fake_can_port ctrl_port;
  sim::simulator sim;
  sim::can_robot robot;
  faults::can_fault_port port;
  can::robot link;
  std::unique_ptr<core::paper_controller> ctrl = std::make_unique<core::paper_controller>();
  control::loop<core::paper_controller> loop;
  std::uint32_t failed_ticks = 0;

  explicit can_rig(const can_fault_config& cfg, std::uint64_t seed = 6)
      : sim(faults::test::corridor_sim(seed)),
        robot(sim, robot_port, clock),
        port(ctrl_port, clock, cfg),
        link(port, clock),
        loop(*ctrl, link.sonar(), link.bump(), link.motor(), clock) {
    core::agent_config ac;
    ac.seed = seed;
    REQUIRE(ctrl->configure(ac) == core::status::ok);
    REQUIRE(robot.start() == core::status::ok);
  }

  static void carry(fakes::fake_can_port& from, fakes::fake_can_port& to) {
    for (const auto& f : from.sent) to.incoming.push_back(f);
    from.sent.clear();
  }
  void step() {
    clock.advance(step_ms);
    (void)robot.poll(0);
    if (robot.cycle_due()) (void)robot.step_and_publish();
    carry(robot_port, ctrl_port);
    (void)link.receive(0);
    if (clock.now_ms() % tick_ms == tick_phase) {
      if (loop.tick_learn() != core::status::ok) ++failed_ticks;
    }
    carry(ctrl_port, robot_port);
  }
  void run_ms(hal::millis ms) {
    for (hal::millis t = 0; t < ms; t += step_ms) step();
  }
  [[nodiscard]] const can::rx_counters& rx() const { return link.stats().rx; }
};

void print_row(const char* fault, std::uint32_t injected, const char* counter, std::uint32_t detected) {
  std::printf("faults-table: can | %s | %u | %s | %u\n", fault, injected, counter, detected);
}

void check_oracle(const can_rig& r) {
  CHECK(r.port.counts().motion_frames > 0);
  CHECK(r.port.counts().motion_without_set == 0);
}

// A cycle that lost a frame (drop or wrong DLC) delivers no set: every
// damaged cycle's partial set is dropped as incomplete, except the ones a
// link loss (three damaged cycles in a row) discards with the assembler's
// history; each loss is followed by a link-up.
void check_damaged_cycles(const can_rig& r) {
  const auto& c = r.port.counts();
  CHECK(r.link.stats().sensor_sets == r.robot.stats().cycles - c.damaged_cycles);
  CHECK(r.rx().incomplete <= c.damaged_cycles);
  CHECK(r.rx().incomplete + r.link.stats().link_losses >= c.damaged_cycles);
  CHECK(r.link.stats().link_ups == r.link.stats().link_losses + 1);
}

}  // namespace

TEST_CASE("CAN, no faults: every cycle is a set, every tick drives", "[faults][can]") {
  can_rig r{can_fault_config{}};
  r.run_ms(60'000);
  CHECK(r.link.stats().sensor_sets == r.robot.stats().cycles);
  CHECK(r.rx().rejected() + r.rx().stale + r.rx().incomplete + r.rx().error_frames == 0);
  CHECK(r.failed_ticks <= 1);  // the first tick may come before the first set
  CHECK(r.link.stats().link_losses == 0);
  CHECK(r.robot.stats().watchdog_stops == 0);
  check_oracle(r);
}

TEST_CASE("CAN, 3% dropped sensor frames: one incomplete set per damaged cycle", "[faults][can]") {
  can_rig r{{.seed = 21, .drop = 0.03}};
  r.run_ms(300'000);
  const auto& c = r.port.counts();
  CHECK(c.dropped > 60);
  check_damaged_cycles(r);
  CHECK(r.link.stats().sensor_sets == c.sets_delivered);
  CHECK(r.rx().rejected() == 0);
  check_oracle(r);
  print_row("sensor frame dropped (3%)", c.dropped, "link incomplete sets (= damaged cycles)", r.rx().incomplete);
  print_row("  damaged cycles", c.damaged_cycles, "link sets missing", r.robot.stats().cycles - r.link.stats().sensor_sets);
  print_row("  ticks refused (no set > 2 cycles)", 0, "loop silent_ticks", r.loop.counters().silent_ticks);
}

TEST_CASE("CAN, 5% duplicated frames: each duplicate is one stale frame, no set lost", "[faults][can]") {
  can_rig r{{.seed = 22, .duplicate = 0.05}};
  r.run_ms(120'000);
  const auto& c = r.port.counts();
  CHECK(c.duplicated > 50);
  CHECK(r.rx().stale == c.duplicated);
  CHECK(r.rx().incomplete == 0);
  CHECK(r.link.stats().sensor_sets == r.robot.stats().cycles);
  CHECK(r.failed_ticks <= 1);
  check_oracle(r);
  print_row("sensor frame duplicated (5%)", c.duplicated, "link stale frames", r.rx().stale);
}

TEST_CASE("CAN, 5% reordered frames: the assembler takes any order within a cycle", "[faults][can]") {
  can_rig r{{.seed = 23, .reorder = 0.05}};
  r.run_ms(120'000);
  const auto& c = r.port.counts();
  CHECK(c.reordered > 50);
  CHECK(r.rx().stale + r.rx().incomplete + r.rx().rejected() == 0);
  CHECK(r.link.stats().sensor_sets == r.robot.stats().cycles);
  check_oracle(r);
  print_row("sensor frames swapped with the next (5%)", c.reordered, "sets lost", r.robot.stats().cycles - r.link.stats().sensor_sets);
}

TEST_CASE("CAN, 3% wrong DLC: each is counted, its cycle's set is dropped", "[faults][can]") {
  can_rig r{{.seed = 24, .wrong_dlc = 0.03}};
  r.run_ms(300'000);
  const auto& c = r.port.counts();
  CHECK(c.wrong_dlc > 60);
  CHECK(r.rx().wrong_dlc == c.wrong_dlc);
  check_damaged_cycles(r);
  check_oracle(r);
  print_row("wrong DLC (3%)", c.wrong_dlc, "link wrong_dlc", r.rx().wrong_dlc);
}

TEST_CASE("CAN, 3% error frames: each counted (bus-off separately), no set lost", "[faults][can]") {
  can_rig r{{.seed = 25, .error_frame = 0.03}};
  r.run_ms(120'000);
  const auto& c = r.port.counts();
  CHECK(c.error_frames > 20);
  CHECK(c.bus_off_frames > 0);
  CHECK(r.rx().error_frames == c.error_frames);
  CHECK(r.rx().bus_off == c.bus_off_frames);
  CHECK(r.link.stats().sensor_sets == r.robot.stats().cycles);
  check_oracle(r);
  print_row("error frame inserted (3%)", c.error_frames, "link error_frames", r.rx().error_frames);
  print_row("  of them bus-off", c.bus_off_frames, "link bus_off", r.rx().bus_off);
}

TEST_CASE("CAN, interface down for 1 s: link lost, no motion, robot stopped, link regained", "[faults][can]") {
  can_rig r{can_fault_config{}};
  r.run_ms(10'000);
  REQUIRE(r.loop.driving());
  const auto motion0 = r.port.counts().motion_frames;
  r.port.take_down(1000);
  r.run_ms(400);
  CHECK(r.link.stats().link_losses == 1);  // 300 ms without a set
  CHECK_FALSE(r.link.link_up());
  CHECK_FALSE(r.loop.driving());
  CHECK(r.link.stats().port_errors > 0);
  CHECK(r.link.stats().tx_failures > 0);  // the loss's stop could not go out
  r.run_ms(590);
  CHECK(r.robot.stats().watchdog_stops == 1);  // so the robot stopped itself
  CHECK(r.sim.commanded().v_mm_s == 0);
  CHECK(r.port.counts().motion_frames == motion0 + 0);
  r.run_ms(2000);
  CHECK(r.link.link_up());
  CHECK(r.link.stats().link_ups == 2);
  CHECK(r.loop.driving());
  CHECK(r.port.counts().motion_frames > motion0);
  check_oracle(r);
  print_row("interface down 1 s", 1, "link link_losses", r.link.stats().link_losses);
  print_row("  link regained after up", 1, "link link_ups - 1", r.link.stats().link_ups - 1);
}

TEST_CASE("CAN, everything at once for 10 minutes: never moves without a fresh set", "[faults][can]") {
  can_rig r{{.seed = 26, .drop = 0.01, .duplicate = 0.01, .reorder = 0.01, .wrong_dlc = 0.01, .error_frame = 0.01}};
  r.run_ms(300'000);
  r.port.take_down(1500);
  r.run_ms(300'000);
  const auto& c = r.port.counts();
  CHECK(r.rx().wrong_dlc == c.wrong_dlc);
  CHECK(r.rx().error_frames == c.error_frames);
  CHECK(r.rx().stale + r.link.stats().link_losses >= c.duplicated);
  CHECK(r.link.stats().sensor_sets == c.sets_delivered);
  // The outage, plus any run of three damaged cycles (~8% of cycles are).
  CHECK(r.link.stats().link_losses >= 1);
  CHECK(r.link.stats().link_ups == r.link.stats().link_losses + 1);
  check_drives_again(r);
  check_oracle(r);
  std::printf("faults-table: can-mixed | frames %u: dropped %u, dup %u, reordered %u, wrong dlc %u, error frames %u, "
              "down 1 | link: sets %u of %u cycles, incomplete %u, stale %u, wrong_dlc %u, error_frames %u, losses %u "
              "| loop: ticks %u, steps %u, stale %u, silent %u, link_down %u | oracle breaches %u\n",
              c.frames, c.dropped, c.duplicated, c.reordered, c.wrong_dlc, c.error_frames, r.link.stats().sensor_sets,
              r.robot.stats().cycles, r.rx().incomplete, r.rx().stale, r.rx().wrong_dlc, r.rx().error_frames,
              r.link.stats().link_losses, r.loop.counters().ticks, r.loop.counters().steps,
              r.loop.counters().stale_ticks, r.loop.counters().silent_ticks, r.loop.counters().link_down,
              c.motion_without_set);
}
