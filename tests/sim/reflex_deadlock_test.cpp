// The safety reflex against the simulator, in the geometry where it used to
// deadlock (learning, q+reflex): the robot's back against a wall, a box
// 160 mm ahead of its front. A controller that only ever asks for forward
// (what the learner's greedy choice in the bump state was) gets backward
// from the reflex, which the wall blocks: before, the robot stayed in
// contact for every step. The reflex must let it out.
#include <catch2/catch.hpp>

#include "rprime/control/safety_reflex.hpp"
#include "rprime/sim/sim_hal.hpp"
#include "rprime/sim/simulator.hpp"

using namespace rprime;

namespace {

sim::world wall_behind_box_ahead() {
  sim::world w;
  w.name = "wall-behind-box-ahead";
  const sim::vec2 c[4] = {{0, 0}, {4000, 0}, {4000, 4000}, {0, 4000}};
  for (int i = 0; i < 4; ++i) (void)w.add_segment({c[i], c[(i + 1) % 4]});
  (void)w.add_segment({{1000, 1000}, {1000, 3000}});  // the wall behind
  // The box: its near face 160 mm ahead of the front (centre 1220 + 0.05 mm, radius 220).
  (void)w.add_box({{1220.05 + 220.0 + 160.0 + 200.0, 2000.0}, {200.0, 300.0}, 0.0});
  return w;
}

}  // namespace

TEST_CASE("the reflex does not hold a robot with a wall behind and a box ahead", "[sim][control]") {
  sim::robot_config rc;
  rc.sonar.noise_fraction = 0.0;
  rc.sonar.dropout = 0.0;
  sim::simulator s(wall_behind_box_ahead(), rc, 7);
  // Backed into the wall: the centre 220 mm + 0.05 mm from it, facing the box.
  REQUIRE(s.set_pose(1220.05, 2000.0, 0.0) == core::status::ok);
  sim::sim_hal h(s);
  (void)h.motor().set_velocity({-150, 0});
  (void)h.tick();  // into contact with the wall
  REQUIRE(h.bump().read().value().any());

  control::safety_reflex reflex(h.sonar(), h.bump(), h.motor(), h.clock());
  std::uint32_t run = 0;
  std::uint32_t longest = 0;
  std::uint32_t collisions = 0;
  for (int step = 0; step < 2000; ++step) {
    for (std::uint8_t d = 0; d < 7; ++d) (void)reflex.sonar().read(d);
    const bool bumped = reflex.bump().read().value().any();
    if (step == 0) REQUIRE(reflex.blocking());  // the deadlock's start: front nearest, bump set
    run = bumped ? run + 1 : 0;
    longest = run > longest ? run : longest;
    collisions += bumped ? 1 : 0;
    (void)reflex.motor().set_velocity({250, 0});
    (void)h.tick();
  }
  INFO("collision steps " << collisions << ", longest run " << longest << ", overrides "
                          << reflex.counters().overrides << ", released " << reflex.counters().released);
  // Held at most one backward and a full turn of spins, then released.
  CHECK(longest <= 1 + reflex.config().max_failed_overrides + 1);
  CHECK(collisions < 2000);
}
