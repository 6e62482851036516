// The controller loop (control/) runs unchanged against the in-process
// simulator backend.
#include <catch2/catch.hpp>

#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/sim_hal.hpp"

using namespace rprime;

TEST_CASE("control::loop learns in the corridor world over sim_hal", "[sim][control]") {
  auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  sim::simulator s(w.value(), sim::robot_config{}, 21);
  sim::sim_hal hal(s);
  static core::paper_controller ctrl;  // large table: static storage, as on a target
  control::loop<core::paper_controller> loop(ctrl, hal.sonar(), hal.bump(), hal.motor(), hal.clock());
  int bumps = 0;
  for (int i = 0; i < 3000; ++i) {
    REQUIRE(loop.tick_learn() == core::status::ok);
    bumps += loop.last().obs.bump ? 1 : 0;
    (void)hal.tick();
  }
  const auto& c = loop.counters();
  CHECK(c.steps == 3000);
  CHECK(c.read_failures == 0);
  CHECK(c.stale_readings == 0);
  CHECK(hal.commands() == 3000);
  CHECK(hal.clock().now_ms() == 300000);
  CHECK(s.odometry_mm() > 1000.0);  // the learner moved the robot
  CHECK(bumps > 0);                 // and, learning from scratch, hit things
}

TEST_CASE("control::loop stops the simulated robot when the link drops", "[sim][control]") {
  auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  sim::simulator s(w.value(), sim::robot_config{}, 5);
  sim::sim_hal hal(s);
  static core::paper_controller ctrl;
  control::loop<core::paper_controller> loop(ctrl, hal.sonar(), hal.bump(), hal.motor(), hal.clock());
  REQUIRE(loop.tick_eval() == core::status::ok);
  (void)hal.tick();
  hal.set_link_down(true);
  for (int i = 0; i < 5; ++i) {
    CHECK(loop.tick_eval() == core::status::link_down);
    (void)hal.tick();
  }
  CHECK(loop.counters().outages == 1);
  CHECK(loop.counters().stops == 1);
  CHECK(s.commanded() == hal::velocity{});  // the stop reached the robot
  const double parked = s.odometry_mm();
  (void)hal.tick();
  CHECK(s.odometry_mm() == parked);
  hal.set_link_down(false);
  CHECK(loop.tick_eval() == core::status::ok);
  CHECK(loop.driving());
}
