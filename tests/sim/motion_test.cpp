#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "rprime/sim/simulator.hpp"
#include "test_worlds.hpp"

using namespace rprime::sim;
using rprime::core::status;
using rprime::sim::testing::quiet_robot;
using rprime::sim::testing::square_room;

namespace {

void run(simulator& sim, rprime::hal::velocity v, int steps, rprime::hal::millis dt = 100) {
  sim.command(v);
  for (int i = 0; i < steps; ++i) (void)sim.advance(dt);
}

}  // namespace

TEST_CASE("driving straight covers v x t along the heading", "[sim][motion]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, deg_to_rad(30)) == status::ok);
  run(sim, {250, 0}, 20);  // 2 s
  const pose p = sim.get_pose();
  CHECK(p.x_mm == Approx(5000 + 500 * std::cos(deg_to_rad(30))));
  CHECK(p.y_mm == Approx(5000 + 500 * std::sin(deg_to_rad(30))));
  CHECK(p.theta_rad == Approx(deg_to_rad(30)));
  CHECK(sim.odometry_mm() == Approx(500));
  CHECK(sim.time_ms() == 2000);
  CHECK(sim.actual_v_mm_s() == Approx(250));
  CHECK(sim.wheels().left_mm_s == Approx(250));
  CHECK(sim.wheels().right_mm_s == Approx(250));
  CHECK_FALSE(sim.bumped());

  run(sim, {-150, 0}, 10);
  CHECK(sim.get_pose().x_mm == Approx(5000 + 350 * std::cos(deg_to_rad(30))));
  CHECK(sim.odometry_mm() == Approx(650));  // backward adds path length too
  CHECK(sim.actual_v_mm_s() == Approx(-150));
}

TEST_CASE("spinning in place turns omega x t and does not translate", "[sim][motion]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, 0.0) == status::ok);
  run(sim, {0, 60}, 15);  // 1.5 s at 60 deg/s
  CHECK(sim.get_pose().theta_rad == Approx(deg_to_rad(90)));
  CHECK(sim.get_pose().x_mm == 5000.0);
  CHECK(sim.get_pose().y_mm == 5000.0);
  CHECK(sim.odometry_mm() == 0.0);
  // R,L = v +/- omega x 300 mm.
  CHECK(sim.wheels().right_mm_s == Approx(deg_to_rad(60) * 300));
  CHECK(sim.wheels().left_mm_s == Approx(-deg_to_rad(60) * 300));
  run(sim, {0, -60}, 45);  // back through 0 to -180 == 180
  CHECK(std::fabs(sim.get_pose().theta_rad) == Approx(pi));
}

TEST_CASE("combined v and omega follow the exact arc", "[sim][motion]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, 0.0) == status::ok);
  run(sim, {200, 45}, 20);  // a quarter circle of radius 200 / (pi/4)
  const double radius = 200 / deg_to_rad(45);
  CHECK(sim.get_pose().x_mm == Approx(5000 + radius));
  CHECK(sim.get_pose().y_mm == Approx(5000 + radius));
  CHECK(sim.get_pose().theta_rad == Approx(pi / 2));
  CHECK(sim.odometry_mm() == Approx(radius * pi / 2).epsilon(1e-3));  // chords, not the arc
}

TEST_CASE("commands are clamped to the robot's limits", "[sim][motion]") {
  simulator sim(square_room(20000), quiet_robot(), 1);
  sim.command(rprime::hal::velocity{1000, -300});
  CHECK(sim.commanded() == rprime::hal::velocity{400, -100});
  sim.command(rprime::hal::velocity{-32768, 32767});
  CHECK(sim.commanded() == rprime::hal::velocity{-400, 100});
  sim.command(rprime::core::action::backward);
  CHECK(sim.commanded() == rprime::hal::velocity{-150, 0});
}

TEST_CASE("the robot stops at a wall and never penetrates it", "[sim][motion][collision]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(2000, 2000, 0.0) == status::ok);
  sim.command(rprime::hal::velocity{400, 0});
  bool was_blocked = false;
  for (int i = 0; i < 100; ++i) {
    const step_info s = sim.advance(100);
    was_blocked = was_blocked || s.blocked;
    REQUIRE(4000 - sim.get_pose().x_mm > 220.0);  // the body never crosses the wall
  }
  CHECK(was_blocked);
  CHECK(sim.get_pose().x_mm == Approx(4000 - 220).margin(0.5));
  CHECK(sim.get_pose().y_mm == 2000.0);
  CHECK(sim.odometry_mm() == Approx(1780).margin(0.5));
  CHECK(sim.actual_v_mm_s() == Approx(0).margin(1e-6));  // stalled
  CHECK(sim.bumped());
  CHECK(sim.clearance() < simulator::contact_tolerance_mm);
  const auto b = sim.bump_state();
  CHECK((b.left && b.right));  // frontal contact
}

TEST_CASE("oblique approaches and circles also stop at contact", "[sim][motion][collision]") {
  world w = square_room(6000);
  REQUIRE(w.add_circle({{4000, 3000}, 300}) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  REQUIRE(sim.set_pose(1000, 2500, deg_to_rad(10)) == status::ok);
  sim.command(rprime::hal::velocity{400, 0});
  for (int i = 0; i < 200; ++i) {
    (void)sim.advance(100);
    REQUIRE(length(vec2{sim.get_pose().x_mm, sim.get_pose().y_mm} - vec2{4000, 3000}) > 520.0);
    for (const segment& e : sim.get_world().edges()) {
      REQUIRE(distance({sim.get_pose().x_mm, sim.get_pose().y_mm}, e) > 220.0);
    }
  }
  CHECK(sim.bumped());
  // Arcing into a corner at speed.
  REQUIRE(sim.set_pose(5000, 5000, deg_to_rad(20)) == status::ok);
  sim.command(rprime::hal::velocity{400, 100});
  for (int i = 0; i < 100; ++i) {
    (void)sim.advance(100);
    for (const segment& e : sim.get_world().edges()) {
      REQUIRE(distance({sim.get_pose().x_mm, sim.get_pose().y_mm}, e) > 220.0);
    }
  }
}

TEST_CASE("bump stays set while in contact and clears when backing off", "[sim][motion][collision]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(3700, 2000, 0.0) == status::ok);
  CHECK_FALSE(sim.bumped());
  sim.command(rprime::core::action::forward);
  // An 80 mm gap at 25 mm per step: contact on the 4th step.
  (void)sim.advance(100);
  (void)sim.advance(100);
  (void)sim.advance(100);
  (void)sim.advance(100);
  REQUIRE(sim.bumped());
  // Pushing on: still bumped, and not moving.
  for (int i = 0; i < 5; ++i) {
    const step_info s = sim.advance(100);
    CHECK(s.blocked);
    CHECK(s.bumped);
    CHECK(s.moved_mm == Approx(0).margin(1e-9));
  }
  // Spinning in place at the wall: still in contact, so still bumped.
  sim.command(rprime::core::action::spin_left);
  CHECK_FALSE(sim.advance(100).blocked);
  CHECK(sim.bumped());
  // Facing away again and one step forward: contact ends.
  sim.command(rprime::core::action::spin_left);
  for (int i = 0; i < 29; ++i) (void)sim.advance(100);  // 180 deg total
  sim.command(rprime::core::action::forward);
  (void)sim.advance(100);
  CHECK_FALSE(sim.bumped());
  CHECK(sim.clearance() == Approx(25).margin(0.1));
}

TEST_CASE("side contact reports the touching side", "[sim][motion][collision]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  // Heading +x along the y = 0 wall: the wall is on the right.
  REQUIRE(sim.set_pose(2000, 220.5, 0.0) == status::ok);
  (void)sim.advance(100);
  CHECK(sim.bumped());
  CHECK(sim.bump_state().right);
  CHECK_FALSE(sim.bump_state().left);
}

TEST_CASE("set_pose refuses overlaps and bad numbers", "[sim][motion]") {
  world w = square_room(4000);
  REQUIRE(w.add_box({{2000, 2000}, {300, 300}, 0}) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  const pose before = sim.get_pose();
  CHECK(sim.set_pose(100, 2000, 0) == status::out_of_range);   // through the wall
  CHECK(sim.set_pose(2000, 2000, 0) == status::out_of_range);  // inside the box
  CHECK(sim.set_pose(2000, 2400, 0) == status::out_of_range);  // overlapping it
  CHECK(sim.set_pose(NAN, 2000, 0) == status::invalid_argument);
  CHECK(sim.get_pose().x_mm == before.x_mm);
  CHECK(sim.set_pose(1000, 1000, 7.0) == status::ok);
  CHECK(sim.get_pose().theta_rad == Approx(7.0 - 2 * pi));
}

TEST_CASE("start poses are in free space with clearance, from the start stream", "[sim][motion]") {
  world w = square_room(4000);
  REQUIRE(w.add_box({{2000, 2000}, {600, 600}, 0.3}) == status::ok);
  simulator sim(w, quiet_robot(), 11);
  CHECK(sim.start_pose_found());
  for (int i = 0; i < 300; ++i) {
    const auto p = sim.sample_start_pose(150);
    REQUIRE(p.ok());
    REQUIRE(sim.set_pose(p.value().x_mm, p.value().y_mm, p.value().theta_rad) == status::ok);
    REQUIRE(sim.clearance() >= 150.0);
  }
  simulator a(w, quiet_robot(), 5), b(w, quiet_robot(), 5);
  CHECK(a.get_pose().x_mm == b.get_pose().x_mm);
  CHECK(a.sample_start_pose().value().y_mm == b.sample_start_pose().value().y_mm);
  // A room too small for the robot has no start pose.
  simulator tiny(square_room(400), quiet_robot(), 1);
  CHECK_FALSE(tiny.start_pose_found());
  CHECK(tiny.sample_start_pose().error() == status::not_found);
}

TEST_CASE("a whole run is deterministic for a seed", "[sim][determinism]") {
  const world w = [] {
    world x = square_room(8000);
    (void)x.add_box({{3000, 3000}, {500, 800}, 0.4});
    (void)x.add_circle({{6000, 5000}, 300});
    dynamic_obstacle p;
    p.kind = dynamic_obstacle::motion::random_walk;
    p.area = {{500, 500}, {7500, 7500}};
    p.start = {6000, 1500};
    (void)x.add_dynamic(p);
    return x;
  }();
  auto trajectory = [&](simulator& sim) {
    std::vector<double> out;
    for (int i = 0; i < 2000; ++i) {
      const sonar_scan s = sim.sense();
      const bool blocked_ahead = s.range_mm[2] < 500 || s.range_mm[3] < 500 || s.range_mm[4] < 500;
      sim.command(sim.bumped() ? rprime::core::action::backward
                  : blocked_ahead ? rprime::core::action::spin_left
                                  : rprime::core::action::forward);
      (void)sim.advance(100);
      out.push_back(sim.get_pose().x_mm);
      out.push_back(sim.get_pose().y_mm);
      out.push_back(sim.get_pose().theta_rad);
      out.push_back(s.range_mm[3]);
    }
    return out;
  };
  simulator a(w, robot_config{}, 42), b(w, robot_config{}, 42), c(w, robot_config{}, 43);
  const auto ta = trajectory(a);
  CHECK(ta == trajectory(b));
  CHECK(ta != trajectory(c));
  CHECK(a.odometry_mm() > 1000.0);  // it actually went somewhere
  a.reset(42);
  CHECK(ta == trajectory(a));
}

TEST_CASE("robot and sonar settings are validated before a simulator is built", "[sim][config]") {
  const world w = square_room(4000);
  CHECK(simulator::check(w, robot_config{}).empty());
  robot_config r;
  r.radius_mm = 0;
  CHECK_THAT(simulator::check(w, r), Catch::Contains("radius_mm"));
  r = {};
  r.actions.forward = {450, 0};
  CHECK_THAT(simulator::check(w, r), Catch::Contains("actions.forward"));
  r = {};
  r.sonars.clear();
  CHECK_THAT(simulator::check(w, r), Catch::Contains("sonars"));
  r = {};
  r.sonar.rays = 0;
  CHECK_THAT(simulator::check(w, r), Catch::Contains("rays"));
  r = {};
  world bad = w;
  bad.sonar.min_range_mm = 6000;  // above max_range_mm
  CHECK_THAT(simulator::check(bad, r), Catch::Contains("max_range_mm"));
  r.sonar.max_range_mm = 8000;  // the robot's override repairs it
  CHECK(simulator::check(bad, r).empty());
  r = {};
  r.control_period_ms = 0;
  CHECK_THROWS_AS(simulator(w, r, 1), std::invalid_argument);
}
