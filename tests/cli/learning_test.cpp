// Does training learn? Whole simulated runs at the paper's settings
// (2000 teacher + 8000 learning steps, corridor world, alpha 0.2,
// epsilon 0.1, gamma 0.9), checked over several seeds.
//
// Note (docs/EXPERIMENTS.md): in this simulator the on-policy collision
// rate of the late learning window is NOT reliably below the early window
// for Q or R (beta 1e-4) - the learned greedy policies loiter at walls
// and exploration bumps there - so these tests check what learning does
// reliably produce: the values of collisions.
#include <catch2/catch.hpp>

#include <memory>

#include "rprime/core/policy_image.hpp"
#include "rprime/host/runner.hpp"
#include "rprime/sim/loader.hpp"

using rprime::action;
using rprime::host::controller;

namespace {

struct trained {
  rprime::host::run_outcome outcome;
  std::unique_ptr<controller> ctrl = std::make_unique<controller>();
};

trained train(rprime::core::algorithm algo, std::uint64_t seed, double beta = 0.001) {
  static const auto world = rprime::sim::open_world("corridor");
  REQUIRE(world.ok());
  rprime::host::run_spec spec;
  spec.agent.algo = algo;
  spec.agent.beta = rprime::core::q30::from_double(beta);
  spec.seed = seed;
  spec.eval_episodes = 0;
  trained t;
  t.outcome = rprime::host::simulate_run(world.value(), rprime::sim::robot_config{}, spec);
  REQUIRE(t.outcome.ok);
  REQUIRE(rprime::host::load_image(*t.ctrl, t.outcome.image.data(), t.outcome.image.size()) == rprime::status::ok);
  return t;
}

action greedy(const controller& c, std::uint16_t s) {
  action best = action::forward;
  for (std::uint8_t a = 1; a < rprime::action_count; ++a) {
    if (c.value(s, static_cast<action>(a)) > c.value(s, best)) best = static_cast<action>(a);
  }
  return best;
}

}  // namespace

TEST_CASE("Q-learning learns that contact costs and backing out of it pays, over 6 seeds") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    INFO("seed " << seed);
    const trained t = train(rprime::core::algorithm::q, seed);
    const controller& c = *t.ctrl;
    CHECK(t.outcome.learn.collisions > 0);  // it met walls, so it had something to learn from
    // An untrained row is all zeros, where the first action (forward) wins.
    CHECK(greedy(c, c.bump_state()) == action::backward);
    CHECK(c.value(c.bump_state(), action::forward).raw < 0);
    CHECK(c.value(c.bump_state(), action::spin_left).raw < 0);
    CHECK(c.value(c.bump_state(), action::spin_right).raw < 0);
  }
}

TEST_CASE("the teacher phase never collides and teaches forward in open space") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    INFO("seed " << seed);
    rprime::host::run_spec spec;
    spec.seed = seed;
    spec.learn_steps = 0;
    spec.eval_episodes = 0;
    static const auto world = rprime::sim::open_world("corridor");
    const auto o = rprime::host::simulate_run(world.value(), rprime::sim::robot_config{}, spec);
    REQUIRE(o.ok);
    CHECK(o.teacher.steps == 2000);
    CHECK(o.teacher.collisions == 0);
    CHECK(o.teacher.forward_fraction() > 0.5);
    CHECK(o.teacher.distance_mm > 20000.0);
  }
}
