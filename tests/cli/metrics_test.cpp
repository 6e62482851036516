#include <catch2/catch.hpp>

#include "rprime/experiment/metrics.hpp"
#include "step_events.hpp"

using rprime::core::action;
using rprime::experiment::eval_recorder;
using rprime::experiment::metrics_recorder;
using rprime::experiment::phase;
using rprime::experiment::step_event;

namespace {

struct feeder {
  rprime::core::observation obs{};
  rprime::core::step_record rec{};
  std::uint64_t step = 0;
  step_event make(phase p, bool bump, action a = action::forward, double moved = 10.0, double x = 0, double y = 0) {
    step_event e = cli_test::truth_step(p, a, bump, moved, x, y);
    e.step = step++;
    e.obs = &obs;
    e.rec = &rec;
    return e;
  }
};

}  // namespace

TEST_CASE("collision steps and contact events are counted separately") {
  metrics_recorder m(4, 3);
  feeder f;
  // teacher: clear, bump, bump, clear -> 2 collision steps, 1 contact
  for (bool b : {false, true, true, false}) m.on_step(f.make(phase::teacher, b));
  // learn: bump, clear, bump, bump, bump, clear -> 4 steps, 2 contacts
  for (bool b : {true, false, true, true, true, false}) m.on_step(f.make(phase::learn, b, action::spin_left));
  m.finish();
  CHECK(m.totals(phase::teacher).collisions == 2);
  CHECK(m.totals(phase::teacher).contacts == 1);
  CHECK(m.totals(phase::learn).collisions == 4);
  CHECK(m.totals(phase::learn).contacts == 2);
  CHECK(m.totals(phase::learn).forward == 0);
  CHECK(m.totals(phase::teacher).forward_fraction() == 1.0);
  CHECK(m.totals(phase::learn).distance_mm == Approx(60.0));
  CHECK(m.learn_tail_collisions() == 2);  // last 3 learn steps: bump, bump, clear
  CHECK(m.learn_head_collisions() == 2);  // first 3 learn steps: bump, clear, bump
  CHECK(m.cumulative_collisions() == 6);
}

TEST_CASE("windows split at the window size and at phase changes") {
  metrics_recorder m(4, 2000);
  feeder f;
  for (int i = 0; i < 6; ++i) m.on_step(f.make(phase::teacher, false));
  for (int i = 0; i < 5; ++i) m.on_step(f.make(phase::learn, i == 0));
  m.finish();
  const auto& w = m.windows();
  REQUIRE(w.size() == 4);
  CHECK(w[0].step_begin == 0);
  CHECK(w[0].step_end == 4);
  CHECK(w[1].step_end == 6);  // the teacher phase ends mid-window
  CHECK(w[1].ph == phase::teacher);
  CHECK(w[2].ph == phase::learn);
  CHECK(w[2].step_begin == 6);
  CHECK(w[2].collisions == 1);
  CHECK(w[2].contacts == 1);
  CHECK(w[3].step_end == 11);
  CHECK(w[3].cumulative_collisions == 1);
}

TEST_CASE("an evaluation episode ending when stuck ends at 50 bump steps in a row") {
  eval_recorder r(rprime::experiment::eval_rules{}, true);
  feeder f;
  int steps = 0;
  bool more = true;
  for (int i = 0; i < 49 && more; ++i, ++steps) more = r.on_step(f.make(phase::eval, true, action::forward, 0.0, i * 100.0));
  CHECK(more);
  CHECK_FALSE(r.on_step(f.make(phase::eval, true, action::forward, 0.0, 5000.0)));
  CHECK(r.episode().stuck);
  CHECK(r.episode().pinned);
  CHECK(r.episode().collisions == 50);
  CHECK(r.episode().contacts == 1);
}

TEST_CASE("spinning in place for 500 steps is parked, not stuck: the episode goes on") {
  eval_recorder r(rprime::experiment::eval_rules{}, true);
  feeder f;
  for (int n = 0; n < 600; ++n) {
    REQUIRE(r.on_step(f.make(phase::eval, false, action::spin_left, 0.0, 1000.0 + static_cast<double>(n % 3), 2000.0)));
  }
  CHECK(r.episode().parked);
  CHECK(r.episode().parked_step == 500);  // the 500th position closes a 500-step window 2 mm wide
  CHECK_FALSE(r.episode().stuck);
  CHECK_FALSE(r.episode().pinned);
}

TEST_CASE("an evaluation episode that keeps moving is not stuck") {
  eval_recorder r;
  feeder f;
  for (int i = 0; i < 2000; ++i) REQUIRE(r.on_step(f.make(phase::eval, i % 100 == 0, action::forward, 2.0, i * 2.0)));
  CHECK_FALSE(r.episode().stuck);  // 500 steps span 998 mm
  CHECK(r.episode().collisions == 20);
  CHECK(r.episode().distance_mm == Approx(4000.0));
}
