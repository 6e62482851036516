// The porting example's HAL (examples/my_robot/src/rover_hal.cpp) against
// its simulated Rover R7: channel order, units, no-echo and age handling,
// the wheel mapping and its clamp, the bumper, and the control loop on top.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "my_robot/rover.hpp"
#include "my_robot/rover_hal.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"

using my_robot::rover;
using rprime::hal::velocity;

namespace {

// At (1000, 1000) facing +x in the 4 m room: left wall (y = 4000) 3000 mm
// away, right wall (y = 0) 1000 mm away, minus the 180 mm body radius.
struct rig {
  rover r{{1000.0, 1000.0, 0.0}};
  my_robot::rover_clock clock{r};
  my_robot::rover_sonar sonar{r};
  my_robot::rover_bump bump{r};
  my_robot::rover_motor motor{r};
};

}  // namespace

TEST_CASE("rover sonar: no result yet reads invalid, not 0 mm", "[lib][my_robot]") {
  rig t;
  REQUIRE(t.sonar.channel_count() == 7);
  for (std::uint8_t ch = 0; ch < 7; ++ch) {
    const auto rd = t.sonar.read(ch);
    REQUIRE(rd.ok());
    CHECK_FALSE(rd.value().valid);
  }
  CHECK(t.sonar.read(7).error() == rprime::core::status::out_of_range);
}

TEST_CASE("rover sonar: channels in rprime order, cm converted to mm, ages by the clock", "[lib][my_robot]") {
  rig t;
  t.r.advance(200);  // one full sweep (7 x 20 ms) and more
  const auto left = t.sonar.read(0);
  const auto right = t.sonar.read(6);
  REQUIRE(left.ok());
  REQUIRE(right.ok());
  REQUIRE(left.value().valid);
  REQUIRE(right.value().valid);
  CHECK(left.value().range_mm == 2820);  // rover transducer 6 (+90 deg)
  CHECK(right.value().range_mm == 820);  // rover transducer 0 (-90 deg)
  CHECK(left.value().range_mm % 10 == 0);
  for (std::uint8_t ch = 0; ch < 7; ++ch) {
    const auto rd = t.sonar.read(ch);
    REQUIRE(rd.ok());
    CHECK(rd.value().age_ms < 140);  // each transducer fires every 140 ms
  }
  t.r.advance(1000);  // the rover keeps sweeping: ages stay below a sweep
  CHECK(t.sonar.read(3).value().age_ms < 140);
  CHECK(t.clock.now_ms() == 1200);
}

TEST_CASE("rover motor: body velocity to wheel speeds, clamped keeping the curvature", "[lib][my_robot]") {
  CHECK(my_robot::to_wheels({250, 0}).left_mm_s == 250);
  CHECK(my_robot::to_wheels({250, 0}).right_mm_s == 250);
  const auto spin = my_robot::to_wheels({0, 60});  // counter-clockwise: right wheel forward
  CHECK(spin.left_mm_s == -157);
  CHECK(spin.right_mm_s == 157);
  const auto fast = my_robot::to_wheels({400, 100});  // 139 / 661 before the clamp
  CHECK(fast.right_mm_s == 500);
  CHECK(fast.left_mm_s == 105);
  const auto back = my_robot::to_wheels({-32768 + 1, 0});
  CHECK(back.left_mm_s == -500);
  CHECK(back.right_mm_s == -500);
}

TEST_CASE("rover motor: drive turns the rover the way the HAL says, stop halts it", "[lib][my_robot]") {
  rig t;
  REQUIRE(t.motor.set_velocity({0, 60}) == rprime::core::status::ok);
  t.r.advance(1000);
  // 314 mm/s wheel difference over a 300 mm track: ~60 deg/s counter-clockwise.
  CHECK(t.r.where().heading_deg == Approx(60.0).margin(0.5));
  REQUIRE(t.motor.stop() == rprime::core::status::ok);
  const double h = t.r.where().heading_deg;
  t.r.advance(500);
  CHECK(t.r.where().heading_deg == h);
}

TEST_CASE("rover bump: driving into a wall stalls and presses the bumper", "[lib][my_robot]") {
  rig t;
  t.r = rover{{1000.0, 1000.0, -90.0}};  // facing the y = 0 wall, 820 mm of room
  REQUIRE(t.motor.set_velocity({250, 0}) == rprime::core::status::ok);
  t.r.advance(5000);
  CHECK(t.r.where().y_mm >= my_robot::rover_radius_mm);
  const auto b = t.bump.read();
  REQUIRE(b.ok());
  CHECK(b.value().left);  // head-on: both switches
  CHECK(b.value().right);
  REQUIRE(t.motor.set_velocity({-150, 0}) == rprime::core::status::ok);
  t.r.advance(1000);
  CHECK_FALSE(t.bump.read().value().any());
}

TEST_CASE("rover HAL under control::loop: every tick steps, nothing stale or failing", "[lib][my_robot]") {
  rig t;
  static rprime::core::paper_controller ctrl;
  ctrl.reset();
  rprime::control::loop<rprime::core::paper_controller> loop(ctrl, t.sonar, t.bump, t.motor, t.clock);
  t.r.advance(200);
  for (int i = 0; i < 500; ++i) {
    REQUIRE(loop.tick_learn() == rprime::core::status::ok);
    t.r.advance(100);
  }
  const auto& c = loop.counters();
  CHECK(c.steps == 500);
  CHECK(c.read_failures == 0);
  CHECK(c.drive_failures == 0);
  CHECK(c.stale_readings == 0);
  CHECK(ctrl.counters().updates == 499);
}
