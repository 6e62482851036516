// The greedy evaluation's report beyond collisions per 1000 steps: dither
// steps (a spin that reverses the previous step's spin), collisions per
// metre, pinned episodes, the run file carrying them, and full length.
#include <catch2/catch.hpp>

#include <string>

#include "rprime/experiment/jobs.hpp"
#include "rprime/experiment/metrics.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/sim/loader.hpp"
#include "step_events.hpp"

using rprime::core::action;
using namespace rprime::experiment;

namespace {

step_event eval_step(action a, bool bump = false, double moved = 0.0, double x = 0.0) {
  return cli_test::truth_step(phase::eval, a, bump, moved, x);
}

}  // namespace

TEST_CASE("dither steps are spins that reverse the previous step's spin") {
  eval_recorder r;
  // L R L R: three reversals; the first step has no previous step
  for (action a : {action::spin_left, action::spin_right, action::spin_left, action::spin_right}) {
    REQUIRE(r.on_step(eval_step(a)));
  }
  CHECK(r.episode().dither == 3);
  // L L, forward, R after forward, backward: no reversal
  for (action a : {action::spin_right, action::spin_right, action::forward, action::spin_left, action::backward,
                   action::spin_left}) {
    REQUIRE(r.on_step(eval_step(a)));
  }
  CHECK(r.episode().dither == 3);
  REQUIRE(r.on_step(eval_step(action::spin_right)));  // after spin_left
  CHECK(r.episode().dither == 4);
  CHECK(r.episode().steps == 11);
}

TEST_CASE("a frozen left/right dither in place is parked and nearly all dither, and runs on when ending when stuck") {
  eval_recorder r(eval_rules{}, true);
  for (int n = 0; n < 700; ++n) {
    REQUIRE(r.on_step(eval_step(n % 2 == 0 ? action::spin_left : action::spin_right, false, 0.0, 1000.0)));
  }
  CHECK_FALSE(r.episode().stuck);  // stuck means pinned
  CHECK(r.episode().parked);
  CHECK_FALSE(r.episode().pinned);
  CHECK(r.episode().steps == 700);
  CHECK(r.episode().dither == 699);
}

TEST_CASE("an evaluation summary reports collisions per metre and the dither share") {
  eval_summary s;
  CHECK(s.collisions_per_m() == 0.0);  // no distance
  CHECK(s.dither_fraction() == 0.0);   // no steps
  s.steps = 2000;
  s.collisions = 30;
  s.distance_mm = 12000.0;
  s.dither = 500;
  CHECK(s.collisions_per_m() == Approx(2.5));
  CHECK(s.dither_fraction() == Approx(0.25));
  CHECK(s.collisions_per_1000() == Approx(15.0));
}

TEST_CASE("run files carry the evaluation's figures, and run files of the old rules are refused") {
  experiment_spec spec;
  run_key k;
  k.condition = 0;
  k.arm = 0;
  k.seed = 3;
  run_outcome o;
  o.ok = true;
  o.eval.episodes = 10;
  o.eval.steps = 4000;
  o.eval.dither = 1234;
  o.eval.stuck = 9;
  o.eval.pinned = 2;
  o.eval.parked = 8;
  o.eval.coverage_cells = 321;
  o.eval.longest_collision_run = 77;
  o.learn_head_collisions = 55;
  const std::string text = run_json(spec, k, o);
  const auto parsed = parse_run_json(text, k);
  REQUIRE(parsed.ok());
  const run_outcome& back = parsed.value();
  CHECK(back.eval.dither == 1234);
  CHECK(back.eval.pinned == 2);
  CHECK(back.eval.parked == 8);
  CHECK(back.eval.coverage_cells == 321);
  CHECK(back.eval.longest_collision_run == 77);
  CHECK(back.learn_head_collisions == 55);
  CHECK(back.eval.steps == 4000);

  std::string old = text;
  const std::string v2 = "rprime-run/2";
  old.replace(old.find(v2), v2.size(), "rprime-run/1");
  const auto refused = parse_run_json(old, k);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().message.find("run its job again") != std::string::npos);
}

TEST_CASE("run files carry every phase and action by name, and refuse names they do not know") {
  experiment_spec spec;
  run_key k;
  k.seed = 4;
  run_outcome o;
  o.ok = true;
  const phase phases[] = {phase::teacher, phase::learn, phase::eval, phase::run};
  const action actions[] = {action::forward, action::spin_right, action::spin_left, action::backward};
  for (int i = 0; i < 4; ++i) {
    window_row w;
    w.ph = phases[i];
    o.windows.push_back(w);
    trajectory_point t;
    t.ph = phases[(i + 1) % 4];
    t.act = actions[i];
    o.trajectory.push_back(t);
  }
  const std::string text = run_json(spec, k, o);
  const auto parsed = parse_run_json(text, k);
  REQUIRE(parsed.ok());
  REQUIRE(parsed.value().windows.size() == 4);
  REQUIRE(parsed.value().trajectory.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(parsed.value().windows[i].ph == phases[i]);
    CHECK(parsed.value().trajectory[i].ph == phases[(i + 1) % 4]);
    CHECK(parsed.value().trajectory[i].act == actions[i]);
  }

  const auto with = [&text](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.rfind(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    return t;
  };
  const auto bad_phase = parse_run_json(with("\"teacher\"", "\"teaching\""), k);
  REQUIRE_FALSE(bad_phase.ok());
  CHECK(bad_phase.error().message.find("malformed trajectory point") != std::string::npos);
  const auto bad_action = parse_run_json(with(std::string("\"") + to_string(action::backward) + "\"", "\"reverse\""), k);
  REQUIRE_FALSE(bad_action.ok());
  CHECK(bad_action.error().message.find("unknown action") != std::string::npos);
}

TEST_CASE("a full-length evaluation episode is marked stuck once and runs on, counting every collision") {
  eval_recorder r;  // the default: full length
  // pinned: 80 collision steps in a row, then free driving
  for (int i = 0; i < 80; ++i) REQUIRE(r.on_step(eval_step(action::forward, true, 0.0, 0.0)));
  CHECK(r.episode().stuck);
  CHECK(r.episode().pinned);
  CHECK(r.episode().stuck_step == 50);
  for (int i = 0; i < 1000; ++i) REQUIRE(r.on_step(eval_step(action::forward, false, 1.0, static_cast<double>(i))));
  CHECK(r.episode().steps == 1080);
  CHECK(r.episode().collisions == 80);
  CHECK(r.episode().parked);            // 80 + 420 steps within x = 0 .. 419 mm
  CHECK(r.episode().parked_step == 500);
  CHECK(r.episode().stuck_step == 50);  // stuck once, when pinned

  eval_recorder cut(eval_rules{}, true);  // --eval-end-when-stuck: the episode ends where it got stuck
  bool more = true;
  int n = 0;
  for (; n < 80 && more; ++n) more = cut.on_step(eval_step(action::forward, true));
  CHECK(n == 50);
  CHECK(cut.episode().collisions == 50);
  CHECK(cut.episode().stuck_step == 50);
}

TEST_CASE("a full-length greedy evaluation runs every episode to its last step") {
  const auto w = rprime::sim::open_world("corridor");
  REQUIRE(w.ok());
  run_spec spec;
  spec.seed = 2;
  // A table taught to love forward, in contact too (forward +100, every
  // other action -700, a bump no penalty): every episode drives into a
  // wall and is pinned there.
  spec.teacher_steps = 0;
  spec.learn_steps = 1500;
  spec.agent.rewards.forward = rprime::core::q16::from_double(100.0);
  spec.agent.rewards.spin_left = rprime::core::q16::from_double(-700.0);
  spec.agent.rewards.spin_right = rprime::core::q16::from_double(-700.0);
  spec.agent.rewards.backward = rprime::core::q16::from_double(-700.0);
  spec.agent.rewards.bump = rprime::core::q16::from_double(0.0);
  spec.eval_episodes = 3;
  spec.eval_steps = 1500;
  CHECK(spec.eval_full_length);  // the default
  spec.eval_full_length = false;
  const run_outcome cut = simulate_run(w.value(), rprime::sim::robot_config{}, spec);
  spec.eval_full_length = true;
  const run_outcome full = simulate_run(w.value(), rprime::sim::robot_config{}, spec);
  REQUIRE(cut.ok);
  REQUIRE(full.ok);
  CHECK(full.table_crc == cut.table_crc);  // learning is untouched
  CHECK(full.eval.steps == std::uint64_t{4500});  // 3 episodes x 1500 steps
  REQUIRE(cut.eval.stuck > 0);
  CHECK(cut.eval.steps < full.eval.steps);

  // One episode: the same steps up to where it got stuck, then more. (Later
  // episodes differ: the evaluation simulator's noise stream has moved on.)
  spec.eval_episodes = 1;
  spec.eval_full_length = false;
  const run_outcome cut1 = simulate_run(w.value(), rprime::sim::robot_config{}, spec);
  spec.eval_full_length = true;
  const run_outcome full1 = simulate_run(w.value(), rprime::sim::robot_config{}, spec);
  REQUIRE(cut1.eval.stuck == 1);
  CHECK(full1.eval.stuck == 1);
  CHECK(full1.eval.pinned >= cut1.eval.pinned);
  CHECK(full1.eval.steps == 1500u);
  CHECK(full1.eval.collisions >= cut1.eval.collisions);
  CHECK(full1.eval.distance_mm >= cut1.eval.distance_mm);
}
