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
#include "rprime/experiment/runner.hpp"
#include "rprime/sim/loader.hpp"

using rprime::core::action;
using rprime::experiment::runtime_controller;

namespace {

struct trained {
  rprime::experiment::run_outcome outcome;
  std::unique_ptr<runtime_controller> ctrl = std::make_unique<runtime_controller>();
};

trained train(rprime::core::algorithm algo, std::uint64_t seed, double beta = 0.001) {
  static const auto world = rprime::sim::open_world("corridor");
  REQUIRE(world.ok());
  rprime::experiment::run_spec spec;
  spec.agent.algo = algo;
  spec.agent.r.beta = rprime::core::q30::from_double(beta);
  spec.seed = seed;
  spec.eval_episodes = 0;
  trained t;
  t.outcome = rprime::experiment::simulate_run(world.value(), rprime::sim::robot_config{}, spec);
  REQUIRE(t.outcome.ok);
  REQUIRE(rprime::experiment::load_image(*t.ctrl, t.outcome.image.data(), t.outcome.image.size()) == rprime::core::status::ok);
  return t;
}

action greedy(const runtime_controller& c, std::uint16_t s) {
  action best = action::forward;
  for (std::uint8_t a = 1; a < rprime::core::action_count; ++a) {
    if (c.value(s, static_cast<action>(a)) > c.value(s, best)) best = static_cast<action>(a);
  }
  return best;
}

}  // namespace

TEST_CASE("Q-learning learns that contact costs and backing out of it pays, over 6 seeds") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    INFO("seed " << seed);
    const trained t = train(rprime::core::algorithm::q, seed);
    const runtime_controller& c = *t.ctrl;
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
    rprime::experiment::run_spec spec;
    spec.seed = seed;
    spec.learn_steps = 0;
    spec.eval_episodes = 0;
    static const auto world = rprime::sim::open_world("corridor");
    const auto o = rprime::experiment::simulate_run(world.value(), rprime::sim::robot_config{}, spec);
    REQUIRE(o.ok);
    CHECK(o.teacher.steps == 2000);
    CHECK(o.teacher.collisions == 0);
    CHECK(o.teacher.forward_fraction() > 0.5);
    CHECK(o.teacher.distance_mm > 20000.0);
  }
}

// ---------------------------------------------------------------- variants through the host

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/turn_encoder.hpp"
#include "rprime/host/policy_file.hpp"

namespace {

// A deterministic observation stream (LCG readings 150..4150 mm, 1 in 16 a bump).
struct obs_stream {
  std::uint32_t x = 7;
  rprime::core::observation next() {
    rprime::core::observation o;
    o.valid_mask = 0x7F;
    for (auto& r : o.range_mm) {
      x = x * 1664525u + 1013904223u;
      r = static_cast<std::uint16_t>(150 + (x >> 8) % 4000);
    }
    x = x * 1664525u + 1013904223u;
    o.bump = (x >> 28) == 0;
    return o;
  }
};

template <class Core>
void same_as_core(Core& core_ctrl, rprime::experiment::encoder_kind enc, bool interpolate) {
  rprime::core::agent_config cfg;
  cfg.algo = rprime::core::algorithm::diffqprime;
  cfg.interpolate = interpolate;
  cfg.prune = interpolate ? 6 : 0;
  cfg.phi_power = 2;
  cfg.seed = 42;
  auto host_ctrl = std::make_unique<runtime_controller>(enc);
  REQUIRE(host_ctrl->configure(cfg) == rprime::core::status::ok);
  core_ctrl.reset();
  REQUIRE(core_ctrl.configure(cfg) == rprime::core::status::ok);
  obs_stream s;
  int differ = 0;
  for (int i = 0; i < 5000; ++i) {
    const rprime::core::observation o = s.next();
    const action a = i < 500 ? host_ctrl->teach_step(o, action::spin_left) : host_ctrl->learn_step(o);
    const action b = i < 500 ? core_ctrl.teach_step(o, action::spin_left) : core_ctrl.learn_step(o);
    differ += a != b ? 1 : 0;
  }
  CHECK(differ == 0);
  CHECK(host_ctrl->table_crc() == core_ctrl.table_crc());
  CHECK(host_ctrl->rho_raw() == core_ctrl.rho_raw());
  CHECK(host_ctrl->counters().updates == 4999);
}

rprime::core::fuzzy_seven_controller g_fuzzy_seven;
rprime::core::seven_signal_controller g_seven;
rprime::core::roaming_controller g_roaming;

}  // namespace

TEST_CASE("runtime_controller steps exactly as the core controller each configuration stands for") {
  static rprime::core::paper_controller paper;
  static rprime::core::fuzzy_paper_controller fuzzy_paper;
  same_as_core(paper, rprime::experiment::encoder_kind::three, false);
  same_as_core(fuzzy_paper, rprime::experiment::encoder_kind::three, true);
  same_as_core(g_seven, rprime::experiment::encoder_kind::seven, false);
  same_as_core(g_fuzzy_seven, rprime::experiment::encoder_kind::seven, true);
  same_as_core(g_roaming, rprime::experiment::encoder_kind::turn, false);
}

TEST_CASE("each encoder's name reads back as that encoder, and other names are refused") {
  using rprime::experiment::encoder_kind;
  for (const encoder_kind e : {encoder_kind::three, encoder_kind::seven, encoder_kind::turn}) {
    encoder_kind back = e == encoder_kind::three ? encoder_kind::turn : encoder_kind::three;
    REQUIRE(rprime::experiment::parse_encoder(to_string(e), back));
    CHECK(back == e);
  }
  encoder_kind kept = encoder_kind::seven;
  CHECK_FALSE(rprime::experiment::parse_encoder("four", kept));
  CHECK_FALSE(rprime::experiment::parse_encoder("Three", kept));
  CHECK_FALSE(rprime::experiment::parse_encoder("", kept));
  CHECK(kept == encoder_kind::seven);
}

TEST_CASE("every variant runs through simulate_run and its saved table replays as saved") {
  static const auto world = rprime::sim::open_world("corridor");
  REQUIRE(world.ok());
  struct variant {
    const char* name;
    rprime::core::algorithm algo;
    rprime::experiment::encoder_kind enc;
    bool interpolate;
    std::uint8_t prune, phi_power;
    double rho_init;
    std::uint32_t anneal;
  } variants[] = {
      {"diffq", rprime::core::algorithm::diffq, rprime::experiment::encoder_kind::three, false, 0, 1, 0, 0},
      {"rprime interpolated phi^2 rho0 annealed", rprime::core::algorithm::rprime, rprime::experiment::encoder_kind::three,
       true, 0, 2, 40, 5000},
      {"q seven interpolated top 8", rprime::core::algorithm::q, rprime::experiment::encoder_kind::seven, true, 8, 1, 0, 0},
      {"diffqprime seven crisp", rprime::core::algorithm::diffqprime, rprime::experiment::encoder_kind::seven, false, 0, 3,
       0, 0},
  };
  for (const variant& v : variants) {
    INFO(v.name);
    rprime::experiment::run_spec spec;
    spec.agent.algo = v.algo;
    spec.agent.interpolate = v.interpolate;
    spec.agent.prune = v.prune;
    spec.agent.phi_power = v.phi_power;
    spec.agent.rho_init = rprime::core::q16::from_double(v.rho_init);
    spec.agent.beta_anneal = v.anneal;
    spec.encoder = v.enc;
    spec.seed = 3;
    spec.teacher_steps = 500;
    spec.learn_steps = 1500;
    spec.eval_episodes = 2;
    spec.eval_steps = 300;
    const rprime::experiment::run_outcome out = rprime::experiment::simulate_run(world.value(), rprime::sim::robot_config{}, spec);
    REQUIRE(out.ok);
    CHECK(out.learn.steps == 1500);
    CHECK(out.saturations == 0);
    CHECK(out.image.size() == rprime::core::image_size_for(spec.agent, rprime::experiment::state_count_of(v.enc)));

    const std::string file = "/tmp/rprime-variant-" + std::to_string(::getpid()) + ".rpt";
    {
      std::ofstream f(file, std::ios::binary | std::ios::trunc);
      f.write(reinterpret_cast<const char*>(out.image.data()), static_cast<std::streamsize>(out.image.size()));
    }
    rprime::core::image_info info;
    const auto loaded = rprime::host::load_policy_as_saved(file, info);
    REQUIRE(loaded.ok());
    const std::unique_ptr<runtime_controller>& back = loaded.value();
    std::remove(file.c_str());
    CHECK(back->encoder() == v.enc);
    CHECK(back->config().interpolate == v.interpolate);
    CHECK(back->config().prune == v.prune);
    CHECK(back->config().phi_power == v.phi_power);
    CHECK(back->config().beta_anneal == v.anneal);
    CHECK(back->table_crc() == out.table_crc);
    // The replayed controller evaluates exactly as one built by hand from the
    // run's spec (same encoder, interpolation, pruning, streams) with the image.
    auto direct = std::make_unique<runtime_controller>(v.enc);
    rprime::core::agent_config ac = spec.agent;
    ac.seed = rprime::experiment::agent_seed(spec.seed);
    REQUIRE(direct->configure(ac) == rprime::core::status::ok);
    REQUIRE(rprime::experiment::load_image(*direct, out.image.data(), out.image.size()) == rprime::core::status::ok);
    rprime::experiment::eval_summary a;
    rprime::experiment::eval_summary b;
    REQUIRE(rprime::experiment::evaluate_greedy(world.value(), rprime::sim::robot_config{}, *back, 77, 2, 300, a).ok());
    REQUIRE(rprime::experiment::evaluate_greedy(world.value(), rprime::sim::robot_config{}, *direct, 77, 2, 300, b).ok());
    CHECK(a.steps == b.steps);
    CHECK(a.collisions == b.collisions);
    CHECK(a.distance_mm == b.distance_mm);
    CHECK(a.forward == b.forward);
  }
}
