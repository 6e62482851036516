// The recommended learner (`--variant default`) learns to roam without
// collisions: greedy, full-length evaluation on the validation world
// `holdout`, on seeds no experiment behind docs/EXPERIMENTS.md used.
//
// Thresholds: the goals of the learner's specification, fixed before the
// first run on these seeds, over 10 seeds 9101..9110, each 2000 teacher +
// 20000 learning steps, then 10 start poses x 2000 steps:
//   - mean collision steps per 1000 evaluation steps <= 2;
//   - no evaluation episode pinned (50 collision steps in a row);
//   - distance >= 70% of the scripted teacher's from the same start poses
//     (summed over the seeds);
//   - coverage (distinct 0.5 m cells per episode) >= 60% of the teacher's
//     (summed over the seeds).
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/experiment/teacher.hpp"
#include "rprime/experiment/variants.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/simulator.hpp"

namespace {

using namespace rprime::experiment;

constexpr std::uint32_t episodes = 10;
constexpr std::uint32_t episode_steps = 2000;

struct totals {
  std::uint64_t steps = 0;
  std::uint64_t collisions = 0;
  std::uint32_t pinned = 0;  // episodes with 50 collision steps in a row
  double distance_mm = 0.0;
  std::uint64_t cells = 0;  // coverage cells, summed over the episodes
};

// Full-length episodes from evaluate_greedy's start poses for run seed
// `seed` (the same simulator seed, the same pose draws), driven greedily by
// `ctrl`, or by the scripted teacher when `teacher` is set (ctrl then only
// watches).
totals drive(const rprime::sim::world& w, runtime_controller& ctrl, std::uint64_t seed, bool teacher) {
  auto made = make_sim_link(w, rprime::sim::robot_config{}, eval_seed(seed));
  REQUIRE(made.ok());
  std::unique_ptr<robot_link> link = std::move(made).value();
  rprime::sim::simulator& sim = *link->simulator();
  phase_runner s(*link, ctrl);
  totals t;
  for (std::uint32_t ep = 0; ep < episodes; ++ep) {
    const auto p = sim.sample_start_pose();
    if (p.ok()) (void)sim.set_pose(p.value().x_mm, p.value().y_mm, p.value().theta_rad);
    (void)link->next_period();
    s.restart_episode();
    reactive_teacher avoider;
    eval_recorder rec(eval_rules{}, false);  // full length; pinned: 50 collision steps in a row
    (void)s.run(teacher ? phase::teacher : phase::eval, episode_steps, &rec, &avoider);
    t.steps += rec.episode().steps;
    t.collisions += rec.episode().collisions;
    t.pinned += rec.episode().pinned ? 1 : 0;
    t.distance_mm += rec.episode().distance_mm;
    t.cells += rec.episode().coverage_cells;
  }
  link->close();
  return t;
}

struct verdict {
  double collisions_per_1000 = 0.0;  // mean over the seeds
  std::uint32_t pinned = 0;
  double learner_mm = 0.0;
  double teacher_mm = 0.0;
  std::uint64_t learner_cells = 0;
  std::uint64_t teacher_cells = 0;
};

// The 10 runs, once per process (each test case below reads them).
const verdict& measure() {
  static const verdict v = [] {
    verdict out;
    const auto world = rprime::sim::open_world("holdout");
    REQUIRE(world.ok());
    arm_def arm;
    REQUIRE(parse_arm("default", arm).ok());
    constexpr std::uint64_t first_seed = 9101;
    constexpr int seeds = 10;
    for (int i = 0; i < seeds; ++i) {
      run_spec spec;
      arm.apply(spec);
      spec.seed = first_seed + static_cast<std::uint64_t>(i);
      spec.learn_steps = 20000;
      spec.eval_episodes = 0;
      const run_outcome run = simulate_run(world.value(), rprime::sim::robot_config{}, spec);
      REQUIRE(run.ok);
      runtime_controller learned(spec.encoder);
      REQUIRE(load_image(learned, run.image.data(), run.image.size()) == rprime::core::status::ok);
      const totals g = drive(world.value(), learned, spec.seed, false);
      runtime_controller watcher;
      const totals t = drive(world.value(), watcher, spec.seed, true);
      REQUIRE(g.steps == std::uint64_t{episodes} * episode_steps);
      out.collisions_per_1000 += 1000.0 * static_cast<double>(g.collisions) / static_cast<double>(g.steps);
      out.pinned += g.pinned;
      out.learner_mm += g.distance_mm;
      out.teacher_mm += t.distance_mm;
      out.learner_cells += g.cells;
      out.teacher_cells += t.cells;
    }
    out.collisions_per_1000 /= seeds;
    return out;
  }();
  return v;
}

}  // namespace

TEST_CASE("the default learner roams holdout greedily: no episode pinned, >= 70% of the teacher's distance, "
          ">= 60% of its coverage",
          "[learning]") {
  const verdict& v = measure();
  INFO("distance " << v.learner_mm / 1000.0 << " m vs the teacher's " << v.teacher_mm / 1000.0 << " m; cells "
                   << v.learner_cells << " vs " << v.teacher_cells << "; " << v.pinned << " pinned episodes");
  CHECK(v.pinned == 0);
  CHECK(v.learner_mm >= 0.7 * v.teacher_mm);
  CHECK(static_cast<double>(v.learner_cells) >= 0.6 * static_cast<double>(v.teacher_cells));
}

TEST_CASE("the default learner's greedy collisions on holdout: <= 2 collision steps per 1000", "[learning]") {
  const verdict& v = measure();
  INFO("mean collision steps per 1000: " << v.collisions_per_1000);
  CHECK(v.collisions_per_1000 <= 2.0);
}
