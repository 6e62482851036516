#include <catch2/catch.hpp>

#include "rprime/sim/sim_hal.hpp"
#include "test_worlds.hpp"

using namespace rprime::sim;
using rprime::core::action;
using rprime::core::status;
using rprime::sim::testing::quiet_robot;
using rprime::sim::testing::square_room;

TEST_CASE("sim_hal drives the simulator through hal::motor::set_velocity", "[sim][hal]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, 0) == status::ok);
  sim_hal hal(sim);
  rprime::hal::motor& motor = hal.motor();
  REQUIRE(motor.set_velocity({250, 0}) == status::ok);
  for (int i = 0; i < 10; ++i) (void)hal.tick();  // 10 x 100 ms
  CHECK(sim.get_pose().x_mm == Approx(5250));
  CHECK(hal.clock().now_ms() == 1000);
  REQUIRE(motor.set_velocity({0, 60}) == status::ok);
  for (int i = 0; i < 15; ++i) (void)hal.tick();
  CHECK(sim.get_pose().theta_rad == Approx(pi / 2));
  REQUIRE(motor.set_velocity({-150, 0}) == status::ok);
  (void)hal.tick();
  CHECK(sim.get_pose().y_mm == Approx(5000 - 15));
  REQUIRE(motor.set_velocity({900, 0}) == status::ok);
  CHECK(sim.commanded().v_mm_s == 400);  // clamped
  REQUIRE(motor.stop() == status::ok);
  CHECK(sim.commanded() == rprime::hal::velocity{});
  CHECK(hal.commands() == 4);
  CHECK(hal.stops() == 1);
}

TEST_CASE("sim_hal sonar and bump report the simulator's state", "[sim][hal]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(2000, 2000, 0) == status::ok);
  sim_hal hal(sim);
  rprime::hal::sonar& sonar = hal.sonar();
  REQUIRE(sonar.channel_count() == 7);
  auto r = sonar.read(3);
  REQUIRE(r.ok());
  CHECK(r.value().range_mm == 1870);
  CHECK(r.value().valid);
  CHECK(r.value().age_ms == 0);
  CHECK(sonar.read(7).error() == status::out_of_range);
  CHECK_FALSE(hal.bump().read().value().any());

  // Drive into the wall: readings shrink, then bump.
  (void)hal.motor().set_velocity({250, 0});
  for (int i = 0; i < 100; ++i) (void)hal.tick();
  CHECK(sonar.read(3).value().range_mm == 200);  // 90 mm: clamped to the minimum
  CHECK(hal.bump().read().value().any());
  CHECK(hal.clock().now_ms() == 10000);
}

TEST_CASE("sim_hal link-down injection fails reads and commands", "[sim][hal]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, 0) == status::ok);
  sim_hal hal(sim);
  (void)hal.motor().set_velocity({250, 0});
  hal.set_link_down(true);
  CHECK(hal.sonar().read(0).error() == status::link_down);
  CHECK(hal.bump().read().error() == status::link_down);
  CHECK(hal.motor().set_velocity({0, 60}) == status::link_down);
  CHECK(sim.commanded() == rprime::hal::velocity{250, 0});  // not reached
  CHECK(hal.motor().stop() == status::link_down);
  CHECK(sim.commanded() == rprime::hal::velocity{});  // but stop still stops
  hal.set_link_down(false);
  CHECK(hal.sonar().read(0).ok());
}

TEST_CASE("a reactive loop over the HAL interfaces runs against the simulator", "[sim][hal]") {
  // What a controller does each period, using only hal:: interfaces.
  simulator sim(square_room(6000), robot_config{}, 4);
  sim_hal h(sim);
  rprime::hal::sonar& sonar = h.sonar();
  rprime::hal::bump& bump = h.bump();
  rprime::hal::motor& motor = h.motor();
  int bumps = 0;
  for (int i = 0; i < 3000; ++i) {
    std::uint16_t front = 5000;
    for (std::uint8_t c = 2; c <= 4; ++c) {
      const auto r = sonar.read(c);
      REQUIRE(r.ok());
      if (r.value().range_mm < front) front = r.value().range_mm;
    }
    const bool hit = bump.read().value().any();
    bumps += hit ? 1 : 0;
    REQUIRE(motor.set_velocity(sim.robot().actions.of(hit ? action::backward : front < 700 ? action::spin_right : action::forward)) ==
            status::ok);
    (void)h.tick();
  }
  CHECK(sim.odometry_mm() > 20000);  // it kept moving
  CHECK(bumps < 300);                // and mostly avoided the walls
  CHECK(h.clock().now_ms() == 300000);
}
