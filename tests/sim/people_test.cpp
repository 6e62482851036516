#include <catch2/catch.hpp>

#include "rprime/sim/simulator.hpp"
#include "test_worlds.hpp"

using namespace rprime::sim;
using rprime::core::status;
using rprime::sim::testing::quiet_robot;
using rprime::sim::testing::square_room;

namespace {

dynamic_obstacle walker_on(std::vector<vec2> path, bool loop, double speed = 400) {
  dynamic_obstacle d;
  d.kind = dynamic_obstacle::motion::path;
  d.waypoints = std::move(path);
  d.loop = loop;
  d.speed_mm_s = speed;
  d.radius_mm = 250;
  return d;
}

}  // namespace

TEST_CASE("a scripted person walks its path at its speed", "[sim][people]") {
  world w = square_room(10000);
  REQUIRE(w.add_dynamic(walker_on({{1000, 9000}, {5000, 9000}}, false)) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 2000, 0) == status::ok);
  for (int i = 0; i < 50; ++i) (void)sim.advance(100);  // 5 s x 400 mm/s = 2000 mm
  CHECK(sim.people()[0].center.x == Approx(3000));
  CHECK(sim.people()[0].center.y == Approx(9000));
  for (int i = 0; i < 75; ++i) (void)sim.advance(100);  // 3000 more: 1000 back from the end
  CHECK(sim.people()[0].center.x == Approx(4000));      // ping-pong
}

TEST_CASE("a looping person returns to the first waypoint", "[sim][people]") {
  world w = square_room(10000);
  REQUIRE(w.add_dynamic(walker_on({{1000, 9000}, {3000, 9000}, {3000, 7000}}, true, 500)) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  REQUIRE(sim.set_pose(8000, 2000, 0) == status::ok);
  const double perimeter = 2000 + 2000 + std::sqrt(2.0) * 2000;
  const int steps = static_cast<int>(std::lround(perimeter / 500 * 10));
  for (int i = 0; i < steps; ++i) (void)sim.advance(100);
  CHECK(sim.people()[0].center.x == Approx(1000).margin(30));
  CHECK(sim.people()[0].center.y == Approx(9000).margin(30));
}

TEST_CASE("a person waits at keep_away_mm instead of walking into the robot", "[sim][people]") {
  world w = square_room(10000);
  REQUIRE(w.add_dynamic(walker_on({{1000, 5000}, {9000, 5000}}, false, 500)) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  REQUIRE(sim.set_pose(5000, 5000, pi / 2) == status::ok);
  for (int i = 0; i < 200; ++i) {
    (void)sim.advance(100);
    REQUIRE(length(sim.people()[0].center - vec2{5000, 5000}) > 470.0 + 150.0);
  }
  CHECK(sim.people()[0].center.x == Approx(5000 - 470 - 150).margin(1));
  CHECK_FALSE(sim.bumped());
  // Backing away: the person follows to its margin, never into contact.
  sim.command(rprime::hal::velocity{0, 90});
  for (int i = 0; i < 10; ++i) (void)sim.advance(100);  // now facing the person (-x)
  sim.command(rprime::core::action::backward);                // and backing away (+x)
  for (int i = 0; i < 30; ++i) {
    (void)sim.advance(100);
    REQUIRE_FALSE(sim.bumped());
  }
  CHECK(sim.get_pose().x_mm == Approx(5000 + 450));
  // It followed: people move first in a step, so it is one robot step (15 mm) behind its margin.
  CHECK(sim.people()[0].center.x == Approx(5450 - 15 - 470 - 150).margin(1));
  // With no margin a person walks right up to contact.
  world w0 = square_room(10000);
  dynamic_obstacle d = walker_on({{1000, 5000}, {9000, 5000}}, false, 500);
  d.keep_away_mm = 0;
  REQUIRE(w0.add_dynamic(d) == status::ok);
  simulator sim0(w0, quiet_robot(), 1);
  REQUIRE(sim0.set_pose(5000, 5000, pi / 2) == status::ok);
  for (int i = 0; i < 200; ++i) (void)sim0.advance(100);
  CHECK(sim0.people()[0].center.x == Approx(5000 - 470).margin(1));
  CHECK(sim0.bumped());
}

TEST_CASE("random walks are deterministic per seed and stay in their area", "[sim][people]") {
  world w = square_room(10000);
  dynamic_obstacle d;
  d.kind = dynamic_obstacle::motion::random_walk;
  d.area = {{1000, 1000}, {6000, 6000}};
  d.start = {3000, 3000};
  d.speed_mm_s = 500;
  d.radius_mm = 250;
  REQUIRE(w.add_dynamic(d) == status::ok);
  REQUIRE(w.add_box({{4500, 4500}, {300, 300}, 0}) == status::ok);  // an obstacle in the area
  auto run = [&](std::uint64_t seed) {
    simulator sim(w, quiet_robot(), seed);
    REQUIRE(sim.set_pose(8500, 8500, 0) == status::ok);
    std::vector<vec2> track;
    for (int i = 0; i < 3000; ++i) {
      (void)sim.advance(100);
      const vec2 c = sim.people()[0].center;
      REQUIRE(c.x >= 1250 - 1e-9);
      REQUIRE(c.x <= 5750 + 1e-9);
      REQUIRE(c.y >= 1250 - 1e-9);
      REQUIRE(c.y <= 5750 + 1e-9);
      REQUIRE_FALSE(sim.get_world().inside_solid(c));
      REQUIRE(sim.get_world().static_clearance(c) >= 250.0);
      track.push_back(c);
    }
    return track;
  };
  const auto a = run(3);
  CHECK(a == run(3));
  CHECK(a != run(4));
  // It really wanders: the track covers a good part of the area.
  double minx = 1e9, maxx = -1e9;
  for (const vec2 p : a) {
    minx = std::min(minx, p.x);
    maxx = std::max(maxx, p.x);
  }
  CHECK(maxx - minx > 2500);
}

TEST_CASE("the robot stops at a person and sonar sees people", "[sim][people]") {
  world w = square_room(10000);
  REQUIRE(w.add_dynamic(walker_on({{7000, 5000}, {7000, 5001}}, false, 0)) == status::ok);  // standing still
  robot_config r = quiet_robot();
  simulator sim(w, r, 1);
  REQUIRE(sim.set_pose(5000, 5000, 0) == status::ok);
  CHECK(sim.sense().range_mm[3] == 7000 - 250 - 5130);
  sim.command(rprime::hal::velocity{400, 0});
  for (int i = 0; i < 50; ++i) (void)sim.advance(100);
  CHECK(sim.get_pose().x_mm == Approx(7000 - 470).margin(0.5));
  CHECK(sim.bumped());
}

TEST_CASE("reset puts people back at their starts", "[sim][people]") {
  world w = square_room(10000);
  REQUIRE(w.add_dynamic(walker_on({{1000, 9000}, {5000, 9000}}, true)) == status::ok);
  simulator sim(w, quiet_robot(), 1);
  for (int i = 0; i < 30; ++i) (void)sim.advance(100);
  CHECK(sim.people()[0].center.x != 1000.0);
  sim.reset(1);
  CHECK(sim.people()[0].center == vec2{1000, 9000});
  CHECK(sim.time_ms() == 0);
  CHECK(sim.odometry_mm() == 0.0);
}
