// The greedy-evaluation metrics (eval_rules, experiment/metrics.hpp) on
// hand-made trajectories, each value computed by hand: a straight line, a
// circle, a pinned episode, a dither in place, and a corridor tour that the
// old net-displacement rule called stuck.
#include <catch2/catch.hpp>

#include <cmath>

#include "rprime/experiment/metrics.hpp"
#include "rprime/experiment/runner.hpp"
#include "step_events.hpp"

using rprime::core::action;
using namespace rprime::experiment;

namespace {

step_event at(action a, bool bump, double moved, double x, double y) {
  return cli_test::truth_step(phase::eval, a, bump, moved, x, y);
}

}  // namespace

TEST_CASE("a straight line: 1000 steps of 25 mm east along y = 260 mm") {
  eval_recorder r;
  // After step i (1..1000) the centre is at x = 10 + 25 i: 35 .. 25010 mm,
  // cells floor(x / 500) = 0 .. 50 in the row floor(260 / 500) = 0.
  for (int i = 1; i <= 1000; ++i) REQUIRE(r.on_step(at(action::forward, false, 25.0, 10.0 + 25.0 * i, 260.0)));
  const eval_episode& e = r.episode();
  CHECK(e.steps == 1000);
  CHECK(e.collisions == 0);
  CHECK(e.distance_mm == Approx(25000.0));
  CHECK(e.coverage_cells == 51);
  CHECK(e.dither == 0);
  CHECK(e.longest_collision_run == 0);
  CHECK_FALSE(e.pinned);
  CHECK_FALSE(e.parked);  // 500 steps span 12.5 m
  CHECK_FALSE(e.stuck);
  eval_summary s;
  s.add(e);
  CHECK(s.metres_per_1000() == Approx(25.0));  // 25 m in 1000 steps
  CHECK(s.collisions_per_1000() == 0.0);
  CHECK(s.coverage_per_episode() == Approx(51.0));
  CHECK(s.dither_fraction() == 0.0);
  CHECK(s.stuck == 0);
  CHECK(s.free_steps == 1000);
}

TEST_CASE("a circle: two laps of radius 900 mm around a grid corner, 1 degree a step") {
  eval_recorder r;
  const double pi = std::acos(-1.0);
  const double step_mm = 2.0 * pi * 900.0 / 360.0;  // 15.708 mm of arc per degree
  for (int k = 0; k < 720; ++k) {
    const double a = (k + 0.5) * pi / 180.0;  // half a degree off the axes: no point on a cell edge
    REQUIRE(r.on_step(at(action::forward, k % 90 == 0, step_mm, 900.0 * std::cos(a), 900.0 * std::sin(a))));
  }
  const eval_episode& e = r.episode();
  // Per quadrant the circle crosses 3 of the 4 cells at that corner (the
  // inner one needs x, y < 500, i.e. r < 707 mm): 12 cells.
  CHECK(e.coverage_cells == 12);
  CHECK(e.distance_mm == Approx(720.0 * step_mm));
  CHECK(e.collisions == 8);  // k = 0, 90, ..., 630
  CHECK(e.contacts == 8);
  CHECK(e.longest_collision_run == 1);
  CHECK_FALSE(e.parked);  // the box of any 500 steps is 1.8 m wide
  CHECK_FALSE(e.stuck);
  eval_summary s;
  s.add(e);
  CHECK(s.metres_per_1000() == Approx(step_mm));  // mm per step = m per 1000 steps
  CHECK(s.collisions_per_1000() == Approx(1000.0 * 8 / 720));
}

TEST_CASE("a small circle inside one cell is parked: moving, but within a 0.5 m box for 500 steps") {
  eval_recorder r;
  const double pi = std::acos(-1.0);
  std::uint64_t n = 0;
  for (int k = 0; k < 600; ++k) {
    const double a = k * pi / 90.0;  // 2 degrees a step
    REQUIRE(r.on_step(at(action::forward, false, 2.0 * pi * 200.0 / 180.0, 250.0 + 200.0 * std::cos(a),
                         250.0 + 200.0 * std::sin(a))));
    ++n;
  }
  CHECK(n == 600);  // full length: the recorder never ends the episode
  CHECK(r.episode().coverage_cells == 1);
  CHECK(r.episode().parked);
  CHECK(r.episode().parked_step == 500);
  CHECK_FALSE(r.episode().stuck);  // parked is reported, stuck means pinned
  CHECK_FALSE(r.episode().pinned);
}

TEST_CASE("pinned: 50 collision steps in a row, not 49") {
  eval_recorder r;
  auto run = [&](int steps, bool bump) {
    for (int i = 0; i < steps; ++i) REQUIRE(r.on_step(at(action::forward, bump, bump ? 0.0 : 25.0, 1000.0, 1000.0)));
  };
  run(30, false);
  run(49, true);  // one short
  CHECK_FALSE(r.episode().pinned);
  run(1, false);
  run(60, true);  // pinned at its 50th step: step 30 + 49 + 1 + 50 = 130
  run(10, false);
  const eval_episode& e = r.episode();
  CHECK(e.pinned);
  CHECK(e.pinned_step == 130);
  CHECK(e.stuck);
  CHECK(e.stuck_step == 130);
  CHECK(e.steps == 150);
  CHECK(e.collisions == 109);
  CHECK(e.contacts == 2);
  CHECK(e.longest_collision_run == 60);
  CHECK(e.distance_mm == Approx(41 * 25.0));

  eval_recorder cut(eval_rules{}, true);  // --eval-end-when-stuck: the episode ends at the 50th
  int n = 0;
  while (cut.on_step(at(action::forward, true, 0.0, 0.0, 0.0))) ++n;
  CHECK(n == 49);
  CHECK(cut.episode().steps == 50);
  CHECK(cut.episode().pinned_step == 50);
}

TEST_CASE("a dither: left/right in place for 600 steps is 599 dither steps, parked at step 500, not stuck") {
  eval_recorder r;
  for (int i = 0; i < 600; ++i) {
    REQUIRE(r.on_step(at(i % 2 == 0 ? action::spin_left : action::spin_right, false, 0.0, 1250.0, 1250.0)));
  }
  const eval_episode& e = r.episode();
  CHECK(e.dither == 599);  // every step but the first reverses the one before
  CHECK(e.coverage_cells == 1);
  CHECK(e.distance_mm == 0.0);
  CHECK(e.parked);
  CHECK(e.parked_step == 500);
  CHECK_FALSE(e.pinned);
  eval_summary s;
  s.add(e);
  CHECK(s.dither_fraction() == Approx(599.0 / 600.0));
  CHECK(s.stuck == 0);
  CHECK(s.parked == 1);
  CHECK(s.pinned == 0);
  CHECK(s.metres_per_1000() == 0.0);
  CHECK(s.has_free());

  // Turning one way, or turns separated by forward, are not dither.
  eval_recorder turns;
  for (action a : {action::spin_left, action::spin_left, action::forward, action::spin_right, action::spin_right,
                   action::backward, action::spin_left}) {
    REQUIRE(turns.on_step(at(a, false, 0.0, 0.0, 0.0)));
  }
  CHECK(turns.episode().dither == 0);
}

TEST_CASE("touring a corridor end to end is not stuck (the old net-displacement rule said it was)") {
  // 250 steps east at 25 mm, 250 back west, twice: every 500-step window
  // starts and ends at the same x (0 m net displacement), 6.25 m apart at
  // the turn.
  eval_recorder r;
  double x = 500.0;
  for (int lap = 0; lap < 2; ++lap) {
    for (int i = 0; i < 250; ++i) REQUIRE(r.on_step(at(action::forward, false, 25.0, x += 25.0, 5000.0)));
    for (int i = 0; i < 250; ++i) REQUIRE(r.on_step(at(action::forward, false, 25.0, x -= 25.0, 5000.0)));
  }
  CHECK_FALSE(r.episode().stuck);
  CHECK_FALSE(r.episode().parked);
  // x runs 500 .. 6750: cells 1 .. 13 of the row floor(5000 / 500) = 10
  CHECK(r.episode().coverage_cells == 13);
}
