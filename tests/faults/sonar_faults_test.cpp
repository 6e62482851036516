// Sonar faults in the simulator (sonar_model: dropout, stuck, zero_reading,
// all_max), what the controller's encoder makes of each, and learning in the
// corridor with 5% dropouts against the same seeds without.
#include <catch2/catch.hpp>

#include <cstdio>

#include "rprime/control/loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/sim_hal.hpp"

using namespace rprime;
using core::fuzzy_set;
using core::three_signal_encoder;

namespace {

const sim::world& corridor() {
  static const auto w = sim::open_world("corridor");
  REQUIRE(w.ok());
  return w.value();
}

sim::robot_config with_sonar(void (*set)(sim::sonar_overrides&)) {
  sim::robot_config r;
  set(r.sonar);
  return r;
}

// The state the paper controller encodes for the simulator's next scan,
// through sim_hal and control::loop (as a robot would be run).
std::uint16_t state_seen(sim::simulator& s, control::loop_counters* counters = nullptr) {
  sim::sim_hal hal(s);
  static core::paper_controller ctrl;
  ctrl.reset();
  control::loop<core::paper_controller> loop(ctrl, hal.sonar(), hal.bump(), hal.motor(), hal.clock());
  REQUIRE(loop.tick_eval() == core::status::ok);
  if (counters != nullptr) *counters = loop.counters();
  return loop.last().step.state;
}

}  // namespace

TEST_CASE("zero readings: a valid 0 mm echo, which the encoder reads as nearest", "[faults][sonar]") {
  sim::simulator s(corridor(), with_sonar([](sim::sonar_overrides& o) { o.zero_reading = 1.0; }), 3);
  const sim::sonar_scan scan = s.sense();
  for (std::size_t i = 0; i < scan.count; ++i) CHECK(scan.range_mm[i] == 0);
  CHECK(scan.valid_mask == 0x7F);
  control::loop_counters c;
  CHECK(state_seen(s, &c) == three_signal_encoder::state_of(fuzzy_set::nearest, fuzzy_set::nearest, fuzzy_set::nearest));
  CHECK(c.invalid_readings == 0);
}

TEST_CASE("all-max readings: valid max range on every disc, indistinguishable from open space", "[faults][sonar]") {
  sim::simulator s(corridor(), with_sonar([](sim::sonar_overrides& o) { o.all_max = 1.0; }), 3);
  const sim::sonar_scan scan = s.sense();
  for (std::size_t i = 0; i < scan.count; ++i) CHECK(scan.range_mm[i] == 5000);
  CHECK(scan.valid_mask == 0x7F);
  CHECK(state_seen(s) == three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::farthest, fuzzy_set::farthest));
}

TEST_CASE("dropouts: no echo, flagged invalid, which the encoder reads as farthest", "[faults][sonar]") {
  sim::simulator s(corridor(), with_sonar([](sim::sonar_overrides& o) { o.dropout = 1.0; }), 3);
  const sim::sonar_scan scan = s.sense();
  CHECK(scan.valid_mask == 0);
  control::loop_counters c;
  CHECK(state_seen(s, &c) == three_signal_encoder::state_of(fuzzy_set::farthest, fuzzy_set::farthest, fuzzy_set::farthest));
  CHECK(c.invalid_readings == 7);
  CHECK(c.steps == 1);  // fresh (age 0) no-echo readings: the loop still drives
}

TEST_CASE("a stuck disc repeats one reading for stuck_ms, and the noise draws are unchanged", "[faults][sonar]") {
  sim::robot_config stuck = with_sonar([](sim::sonar_overrides& o) {
    o.stuck = 1.0;  // every disc sticks whenever it is free
    o.stuck_ms = 500;
  });
  sim::simulator a(corridor(), stuck, 9);
  sim::simulator b(corridor(), sim::robot_config{}, 9);
  REQUIRE(a.get_pose().x_mm == b.get_pose().x_mm);
  int changes_inside_block = 0;
  int differs_from_truth = 0;
  sim::sonar_scan block_start{};
  for (int k = 0; k < 40; ++k) {
    a.command(hal::velocity{0, 40});  // spinning in place: every disc's range keeps changing
    b.command(hal::velocity{0, 40});
    const sim::sonar_scan sa = a.sense();
    const sim::sonar_scan sb = b.sense();
    if (k % 5 == 0) {
      // A new stick starts at 0, 500, 1000 ms ...: the reading of that instant.
      block_start = sa;
      for (std::size_t i = 0; i < sa.count; ++i) CHECK(sa.range_mm[i] == sb.range_mm[i]);
      CHECK(sa.valid_mask == sb.valid_mask);
    } else {
      for (std::size_t i = 0; i < sa.count; ++i) {
        changes_inside_block += sa.range_mm[i] != block_start.range_mm[i] ? 1 : 0;
        differs_from_truth += sa.range_mm[i] != sb.range_mm[i] ? 1 : 0;
      }
    }
    (void)a.advance(100);
    (void)b.advance(100);
  }
  CHECK(changes_inside_block == 0);
  CHECK(differs_from_truth > 50);  // the world did change under the stuck discs
}

TEST_CASE("fault models that never fire leave every scan bit-identical", "[faults][sonar]") {
  sim::robot_config armed = with_sonar([](sim::sonar_overrides& o) {
    o.stuck = 1e-300;
    o.zero_reading = 1e-300;
    o.all_max = 1e-300;
  });
  sim::simulator a(corridor(), armed, 12);
  sim::simulator b(corridor(), sim::robot_config{}, 12);
  for (int k = 0; k < 500; ++k) {
    const hal::velocity v{static_cast<std::int16_t>(k % 7 == 0 ? -150 : 250), static_cast<std::int16_t>(k % 3 ? 0 : 60)};
    a.command(v);
    b.command(v);
    const sim::sonar_scan sa = a.sense();
    const sim::sonar_scan sb = b.sense();
    REQUIRE(sa.valid_mask == sb.valid_mask);
    for (std::size_t i = 0; i < sa.count; ++i) REQUIRE(sa.range_mm[i] == sb.range_mm[i]);
    (void)a.advance(100);
    (void)b.advance(100);
  }
}

TEST_CASE("zero readings at a 5% rate read nearest exactly that often", "[faults][sonar]") {
  sim::simulator s(corridor(), with_sonar([](sim::sonar_overrides& o) { o.zero_reading = 0.05; }), 5);
  int zeros = 0;
  const int scans = 4000;
  for (int k = 0; k < scans; ++k) {
    const sim::sonar_scan sc = s.sense();
    for (std::size_t i = 0; i < sc.count; ++i) zeros += sc.range_mm[i] == 0 ? 1 : 0;
    (void)s.advance(100);
  }
  const double rate = zeros / (7.0 * scans);
  CHECK(rate > 0.045);
  CHECK(rate < 0.055);
}

TEST_CASE("the [sonar] fault keys load from a world file and are range-checked", "[faults][sonar]") {
  const char* ok = R"(
[sonar]
dropout = 0.05
stuck = 0.01
stuck_ms = 1500
zero_reading = 0.02
all_max = 0.001
[[wall]]
points = [[0, 0], [5000, 0]]
)";
  const auto w = sim::parse_world_toml(ok, "faults.toml");
  REQUIRE(w.ok());
  sim::sonar_model m{};
  w.value().sonar.apply_to(m);
  CHECK(m.dropout == 0.05);
  CHECK(m.stuck == 0.01);
  CHECK(m.stuck_ms == 1500);
  CHECK(m.zero_reading == 0.02);
  CHECK(m.all_max == 0.001);
  const auto bad = sim::parse_world_toml("[sonar]\nstuck = 1.5\n[[wall]]\npoints = [[0, 0], [5000, 0]]\n", "bad.toml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("sonar.stuck") != std::string::npos);
  const auto bad_ms = sim::parse_world_toml("[sonar]\nstuck_ms = 0\n[[wall]]\npoints = [[0, 0], [5000, 0]]\n", "bad.toml");
  REQUIRE_FALSE(bad_ms.ok());
  sim::robot_config r;
  r.sonar.all_max = -0.1;
  CHECK(sim::validate(r).find("sonar.all_max") != std::string::npos);
}

// The convergence criterion, fixed before any run was looked at: R' at the
// paper's settings (2000 teacher + 8000 learning steps, corridor), seeds
// 1..6, the same seeds with and without 5% sonar dropouts (training and the
// greedy evaluation both see the dropouts). Learning still converges when
//  (1) the greedy action of the bump state is `backward` in at least as
//      many seeds as without faults, minus one; and
//  (2) the final greedy policy's mean collision rate (5 episodes x 2000
//      steps per seed) is at most 1.5 x the no-fault mean + 1 per 1000 steps.
TEST_CASE("R' still converges in the corridor with 5% sonar dropouts", "[faults][sonar][learning]") {
  struct arm {
    int backward_seeds = 0;
    double collisions_per_1000 = 0.0;
  } clean, faulty;
  sim::robot_config dropouts;
  dropouts.sonar.dropout = 0.05;
  constexpr int seeds = 6;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    for (arm* a : {&clean, &faulty}) {
      experiment::run_spec spec;
      spec.seed = seed;
      spec.eval_episodes = 5;
      const experiment::run_outcome o =
          experiment::simulate_run(corridor(), a == &faulty ? dropouts : sim::robot_config{}, spec);
      REQUIRE(o.ok);
      auto ctrl = std::make_unique<core::paper_controller>();
      REQUIRE(core::load_image(*ctrl, o.image.data(), o.image.size()) == core::status::ok);
      const std::uint16_t s = core::paper_controller::bump_state;
      core::action best = core::action::forward;
      for (std::uint8_t k = 1; k < core::action_count; ++k) {
        if (ctrl->value(s, static_cast<core::action>(k)) > ctrl->value(s, best)) best = static_cast<core::action>(k);
      }
      a->backward_seeds += best == core::action::backward ? 1 : 0;
      a->collisions_per_1000 += o.eval.collisions_per_1000() / seeds;
      std::printf("faults-table: sonar-learning | seed %u | %s | bump greedy %s | eval collisions/1000 %.2f | "
                  "mm/step %.1f | forward %.2f | stuck %u/%u | learn collisions %u\n",
                  static_cast<unsigned>(seed), a == &faulty ? "5% dropouts" : "no faults", to_string(best),
                  o.eval.collisions_per_1000(),
                  o.eval.steps ? o.eval.distance_mm / static_cast<double>(o.eval.steps) : 0.0,
                  o.eval.steps ? static_cast<double>(o.eval.forward) / static_cast<double>(o.eval.steps) : 0.0,
                  o.eval.stuck, o.eval.episodes, static_cast<unsigned>(o.learn.collisions));
    }
  }
  std::printf("faults-table: sonar-learning | summary | backward in bump: %d/%d clean, %d/%d dropouts | "
              "mean eval collisions/1000: %.2f clean, %.2f dropouts\n",
              clean.backward_seeds, seeds, faulty.backward_seeds, seeds, clean.collisions_per_1000,
              faulty.collisions_per_1000);
  CHECK(faulty.backward_seeds >= clean.backward_seeds - 1);
  CHECK(faulty.collisions_per_1000 <= 1.5 * clean.collisions_per_1000 + 1.0);
}
