// The learning-curve criterion: for a configuration that learns, collisions in
// the late learning window fall clearly below the early window.
//
// The configuration, R' on the seven-disc encoder interpolated over the 8
// heaviest neighbour states (`rprime-seven-interp8`), was chosen from the
// 30-seed sweep of docs/EXPERIMENTS.md (seeds 1..30: late < early in
// 101 of 120 runs over four worlds). This test uses seeds it never saw,
// 101..120, and thresholds fixed before running it: summed over the 20
// seeds, late <= 0.85 x early, and late < early in at least 13 of them.
#include <catch2/catch.hpp>

#include <string>

#include "rprime/experiment/experiment.hpp"

using namespace rprime;
using namespace rprime::experiment;

TEST_CASE("rprime-seven-interp8 collides less in the late learning window than in the early one (20 unseen seeds)") {
  experiment_spec spec;
  arm_def arm;
  REQUIRE(parse_arm("rprime-seven-interp8", arm).ok());
  spec.arms = {arm};
  spec.seeds = 20;
  spec.first_seed = 101;
  spec.base.eval_episodes = 0;  // the learning curve only
  spec.jobs = 2;
  spec.progress = false;
  experiment_result res;
  REQUIRE(run_experiment(spec, res).ok());
  REQUIRE(res.outcomes.size() == 20);
  std::uint64_t early_sum = 0, late_sum = 0;
  int falls = 0;
  for (const run_outcome& o : res.outcomes) {
    std::uint64_t first_learn = ~std::uint64_t{0}, last_learn = 0;
    for (const window_row& w : o.windows) {
      if (w.ph != phase::learn) continue;
      first_learn = std::min(first_learn, w.step_begin);
      last_learn = std::max(last_learn, w.step_end);
    }
    std::uint64_t early = 0, late = 0;
    for (const window_row& w : o.windows) {
      if (w.ph != phase::learn) continue;
      if (w.step_end <= first_learn + 2000) early += w.collisions;
      if (w.step_begin >= last_learn - 2000) late += w.collisions;
    }
    CHECK(late == o.learn_tail_collisions);
    early_sum += early;
    late_sum += late;
    falls += late < early ? 1 : 0;
  }
  INFO("early " << early_sum << " late " << late_sum << ", late < early in " << falls << " of 20 seeds");
  CHECK(static_cast<double>(late_sum) <= 0.85 * static_cast<double>(early_sum));
  CHECK(falls >= 13);
}
