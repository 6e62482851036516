#include <catch2/catch.hpp>

#include <bit>
#include <cmath>

#include "rprime/sim/simulator.hpp"
#include "test_worlds.hpp"

using namespace rprime::sim;
using rprime::sim::testing::quiet_robot;
using rprime::sim::testing::square_room;

namespace {

std::uint16_t mm(double d) { return static_cast<std::uint16_t>(std::lround(d)); }

}  // namespace

TEST_CASE("noise-free sonar reads the analytic distances in a box room", "[sim][sonar]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  const sonar_scan s = sim.sense();
  REQUIRE(s.count == 7);
  CHECK(s.valid_mask == 0x7F);
  // Side discs at (100, +/-100) point straight at the side walls.
  CHECK(s.range_mm[0] == mm(4000 - 2100));
  CHECK(s.range_mm[6] == mm(2000 - 100));
  // The centre disc at (130, 0): 4000 - 2130.
  CHECK(s.range_mm[3] == mm(4000 - 2130));
  // Discs at +/-15 deg: nearest ray is the cone's inner edge (0 deg), so the
  // perpendicular distance from the disc.
  CHECK(s.range_mm[2] == mm(4000 - 2130));
  CHECK(s.range_mm[4] == mm(4000 - 2130));
  // Discs at +/-30 deg: the cone's inner edge is at 15 deg.
  CHECK(s.range_mm[1] == mm((4000 - 2120) / std::cos(deg_to_rad(15))));
  CHECK(s.range_mm[5] == mm((4000 - 2120) / std::cos(deg_to_rad(15))));
}

TEST_CASE("sonar follows the robot's heading", "[sim][sonar]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(1000, 1500, deg_to_rad(90)) == rprime::core::status::ok);
  const sonar_scan s = sim.sense();
  CHECK(s.range_mm[3] == mm(4000 - 1500 - 130));  // forward is +y
  CHECK(s.range_mm[0] == mm(1000 - 100));         // left is -x
  CHECK(s.range_mm[6] == mm(4000 - 1000 - 100));  // right is +x
}

TEST_CASE("a single ray per cone reads along the disc axis", "[sim][sonar]") {
  robot_config r = quiet_robot();
  r.sonar.rays = 1;
  simulator sim(square_room(4000), r, 1);
  REQUIRE(sim.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  const sonar_scan s = sim.sense();
  CHECK(s.range_mm[1] == mm(std::min((4000 - 2120) / std::cos(deg_to_rad(30)), (4000 - 2080) / std::sin(deg_to_rad(30)))));
}

TEST_CASE("sonar sees circles and clamps near and far readings", "[sim][sonar]") {
  world w = square_room(20000);
  REQUIRE(w.add_circle({{10000 + 130 + 1000 + 250, 10000}, 250}) == rprime::core::status::ok);
  simulator sim(w, quiet_robot(), 1);
  REQUIRE(sim.set_pose(10000, 10000, 0.0) == rprime::core::status::ok);
  sonar_scan s = sim.sense();
  CHECK(s.range_mm[3] == 1000);
  CHECK(s.valid(3));
  // Nothing within 5000 mm to the sides: max range, flagged as no echo.
  CHECK(s.range_mm[0] == 5000);
  CHECK_FALSE(s.valid(0));
  CHECK(s.range_mm[6] == 5000);
  CHECK_FALSE(s.valid(6));
  // Closer than the minimum range reads the minimum, and is valid.
  REQUIRE(sim.set_pose(10000, 19700, 0.0) == rprime::core::status::ok);
  s = sim.sense();
  CHECK(s.range_mm[0] == 200);
  CHECK(s.valid(0));
}

TEST_CASE("specular loss: no echo beyond the incidence limit", "[sim][sonar]") {
  robot_config r = quiet_robot();
  r.sonar.specular = true;
  // Facing the x = 4000 wall at 45 deg: the centre disc's cone spans 30..60
  // deg of incidence, all beyond 22.5, so no ray returns.
  simulator oblique(square_room(4000), r, 1);
  REQUIRE(oblique.set_pose(2000, 1000, deg_to_rad(45)) == rprime::core::status::ok);
  const sonar_scan s = oblique.sense();
  CHECK_FALSE(s.valid(3));
  CHECK(s.range_mm[3] == 5000);
  // Head-on still echoes.
  REQUIRE(oblique.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  CHECK(oblique.sense().valid(3));
  // Without specular loss the same oblique pose echoes.
  r.sonar.specular = false;
  simulator diffuse(square_room(4000), r, 1);
  REQUIRE(diffuse.set_pose(2000, 1000, deg_to_rad(45)) == rprime::core::status::ok);
  CHECK(diffuse.sense().valid(3));
}

TEST_CASE("sonar noise has sigma = fraction x range, and is seeded", "[sim][sonar]") {
  robot_config r;
  r.sonar.noise_fraction = 0.01;
  simulator sim(square_room(6000), r, 7);
  REQUIRE(sim.set_pose(3000, 3000, 0.0) == rprime::core::status::ok);
  const double truth = 6000 - 3130;
  double sum = 0, sq = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double v = sim.sense().range_mm[3];
    sum += v;
    sq += v * v;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sq / n - mean * mean);
  CHECK(mean == Approx(truth).margin(3.0));      // se of the mean ~0.45 mm
  CHECK(sd == Approx(0.01 * truth).epsilon(0.1));  // 28.7 mm +/- 10 %

  simulator a(square_room(6000), r, 99), b(square_room(6000), r, 99), c(square_room(6000), r, 100);
  for (simulator* s : {&a, &b, &c}) REQUIRE(s->set_pose(3000, 3000, 0.0) == rprime::core::status::ok);
  bool all_equal = true, any_differs = false;
  for (int i = 0; i < 50; ++i) {
    const auto sa = a.sense(), sb = b.sense(), sc = c.sense();
    all_equal = all_equal && sa.range_mm == sb.range_mm;
    any_differs = any_differs || sa.range_mm != sc.range_mm;
  }
  CHECK(all_equal);
  CHECK(any_differs);
}

TEST_CASE("dropouts turn readings into flagged no-echo", "[sim][sonar]") {
  robot_config r = quiet_robot();
  r.sonar.dropout = 1.0;
  simulator all(square_room(4000), r, 3);
  REQUIRE(all.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  const sonar_scan s = all.sense();
  CHECK(s.valid_mask == 0);
  CHECK(s.range_mm[3] == 5000);

  r.sonar.dropout = 0.25;
  simulator some(square_room(4000), r, 3);
  REQUIRE(some.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  int lost = 0;
  const int scans = 1000;
  for (int i = 0; i < scans; ++i) lost += 7 - std::popcount(some.sense().valid_mask);
  CHECK(lost == Approx(0.25 * 7 * scans).epsilon(0.1));
}

TEST_CASE("world [sonar] settings apply and the robot's override them", "[sim][sonar]") {
  world w = square_room(4000);
  w.sonar.max_range_mm = 1500;
  w.sonar.noise_fraction = 0.0;
  robot_config r;
  r.sonar.dropout = 0.0;
  simulator sim(w, r, 1);
  CHECK(sim.sonar().max_range_mm == 1500);
  REQUIRE(sim.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  CHECK_FALSE(sim.sense().valid(3));  // 1870 mm is beyond 1500
  r.sonar.max_range_mm = 3000;
  simulator sim2(w, r, 1);
  CHECK(sim2.sonar().max_range_mm == 3000);
  REQUIRE(sim2.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  CHECK(sim2.sense().range_mm[3] == 1870);
}

TEST_CASE("every sense() consumes the same draws whatever the geometry", "[sim][sonar]") {
  // Two robots in different places with the same seed: after k scans the
  // noise stream is in the same state, so the relative noise matches.
  robot_config r;
  r.sonar.noise_fraction = 0.02;
  simulator near(square_room(4000), r, 5), far(square_room(20000), r, 5);
  REQUIRE(near.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  REQUIRE(far.set_pose(10000, 10000, 0.0) == rprime::core::status::ok);  // mostly no echo
  for (int i = 0; i < 20; ++i) {
    (void)near.sense();
    (void)far.sense();
  }
  REQUIRE(far.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);  // room corner region, same distances ahead
  const auto a = near.sense(), b = far.sense();
  CHECK(a.range_mm[6] == b.range_mm[6]);  // the right wall (y = 0) is the same 1900 mm in both
}

TEST_CASE("to_observation copies the 7 discs, the mask and the bump", "[sim][sonar]") {
  simulator sim(square_room(4000), quiet_robot(), 1);
  REQUIRE(sim.set_pose(2000, 2000, 0.0) == rprime::core::status::ok);
  const rprime::core::observation o = sim.sense().to_observation(true);
  CHECK(o.range_mm[3] == 1870);
  CHECK(o.valid_mask == 0x7F);
  CHECK(o.bump);
}
