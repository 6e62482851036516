// Why 5% sonar dropouts cut R'-learning's collisions (docs/EXPERIMENTS.md,
// "The spin trap, and what sonar dropouts reveal"):
//  - not by skipping work: with dropouts every tick of the control loop is
//    stepped, learned from and counted (no stale, silent or failed tick);
//  - but by breaking the spin trap: without perturbations the learner parks
//    in one front-nearest state, spins left/right there, and that state's
//    values collapse (ρ > the spin reward); a rare random change of the
//    encoded state stops the collapse. Zero readings (a valid "nearest")
//    do the same as dropouts ("farthest"), so it is not a farthest bias.
#include <catch2/catch.hpp>

#include <cstdio>
#include <memory>

#include "rprime/core/controller.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/experiment/runtime_controller.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/sim/loader.hpp"

using namespace rprime;

namespace {

const sim::world& corridor() {
  static const auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  return w.value();
}

// Counts the steps a sink sees and their collision steps.
class counting_sink final : public experiment::step_sink {
 public:
  bool on_step(const experiment::step_event& e) override {
    ++steps;
    collisions += e.bump_after ? 1u : 0u;
    invalid_steps += e.obs != nullptr && e.obs->valid_mask != 0x7Fu ? 1u : 0u;
    return true;
  }
  std::uint32_t steps = 0;
  std::uint32_t collisions = 0;
  std::uint32_t invalid_steps = 0;  // steps whose observation had a disc flagged invalid
};

// The lowest table value of a saved R' run (three-signal encoder), as double.
double min_table_value(const experiment::run_outcome& o) {
  auto ctrl = std::make_unique<core::paper_controller>();
  REQUIRE(core::load_image(*ctrl, o.image.data(), o.image.size()) == core::status::ok);
  double lowest = 0.0;
  for (std::uint16_t s = 0; s < core::paper_controller::state_count; ++s) {
    for (std::uint8_t a = 0; a < core::action_count; ++a) {
      const double v = ctrl->value(s, static_cast<core::action>(a)).to_double();
      lowest = v < lowest ? v : lowest;
    }
  }
  return lowest;
}

}  // namespace

TEST_CASE("with 5% sonar dropouts every loop tick is stepped, learned from and counted", "[faults][sonar]") {
  sim::robot_config r;
  r.sonar.dropout = 0.05;
  auto made = experiment::make_sim_link(corridor(), r, 7);
  REQUIRE(made.ok());
  std::unique_ptr<experiment::robot_link> link = std::move(made).value();
  experiment::runtime_controller ctrl;
  core::agent_config ac;
  ac.seed = experiment::agent_seed(7);
  REQUIRE(ctrl.configure(ac) == core::status::ok);
  experiment::phase_runner s(*link, ctrl);
  counting_sink sink;
  constexpr std::uint32_t steps = 3000;
  const experiment::phase_result pr = s.run(experiment::phase::learn, steps, &sink);
  REQUIRE(pr.reason == experiment::phase_end::completed);

  const control::loop_counters& c = s.loop_counters();
  CHECK(c.ticks == steps);  // no tick refused and retried
  CHECK(c.steps == steps);
  CHECK(c.stale_ticks == 0);
  CHECK(c.silent_ticks == 0);
  CHECK(c.read_failures == 0);
  CHECK(c.outages == 0);
  CHECK(sink.steps == steps);
  // The agent updated its table on every step after the first (which has no
  // previous state): dropout steps are learned from like any other.
  CHECK(ctrl.counters().updates == steps - 1);
  // 7 discs x 5%: ~1050 dropped readings (plus a few true no-echo ones),
  // on ~30% of the steps (1 - 0.95^7).
  CHECK(c.invalid_readings >= 900);
  CHECK(c.invalid_readings <= 1400);
  CHECK(sink.invalid_steps >= 750);
  CHECK(sink.invalid_steps <= 1100);
  std::printf("faults-table: dropout-ticks | ticks %u | steps %u | stale %u | silent %u | failed %u | invalid readings %u "
              "| steps with an invalid disc %u | collision steps %u\n",
              c.ticks, c.steps, c.stale_ticks, c.silent_ticks, c.read_failures, c.invalid_readings, sink.invalid_steps,
              sink.collisions);
}

// Thresholds from the CLI measurements (seeds 1..24, docs/EXPERIMENTS.md):
// the lowest table value after 2000 teacher + 8000 learning steps has a
// median of -11400 without faults and -1340 with 1% dropouts; here seeds
// 1..6 (no evaluation), the mean of the per-seed lowest value.
TEST_CASE("without state perturbations R' values collapse in a spin trap, and 1% dropouts or zero readings stop it",
          "[faults][sonar][learning]") {
  sim::robot_config clean;
  sim::robot_config dropouts;
  dropouts.sonar.dropout = 0.01;
  sim::robot_config zeros;
  zeros.sonar.zero_reading = 0.01;
  struct arm {
    const char* name = nullptr;
    const sim::robot_config* robot = nullptr;
    double mean_lowest = 0.0;
    double mean_collisions = 0.0;
    double mean_distance_m = 0.0;
  } arms[] = {{"no faults", &clean}, {"1% dropouts", &dropouts}, {"1% zero readings", &zeros}};
  constexpr int seeds = 6;
  for (arm& a : arms) {
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      experiment::run_spec spec;
      spec.seed = seed;
      spec.eval_episodes = 0;
      const experiment::run_outcome o = experiment::simulate_run(corridor(), *a.robot, spec);
      REQUIRE(o.ok);
      REQUIRE(o.learn.steps == spec.learn_steps);
      a.mean_lowest += min_table_value(o) / seeds;
      a.mean_collisions += static_cast<double>(o.learn.collisions) / seeds;
      a.mean_distance_m += o.learn.distance_mm / 1000.0 / seeds;
    }
    std::printf("faults-table: spin-trap | %s | mean lowest value %.0f | learn collisions %.1f | distance %.1f m\n",
                a.name, a.mean_lowest, a.mean_collisions, a.mean_distance_m);
  }
  CHECK(arms[0].mean_lowest < -5000.0);
  CHECK(arms[1].mean_lowest > -3000.0);
  CHECK(arms[2].mean_lowest > -3000.0);
  // Fewer collisions while driving further: not by moving less.
  for (int k = 1; k <= 2; ++k) {
    CHECK(arms[k].mean_collisions < 0.5 * arms[0].mean_collisions);
    CHECK(arms[k].mean_distance_m > 1.5 * arms[0].mean_distance_m);
  }
}
