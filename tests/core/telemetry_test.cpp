// Compile-time telemetry (controller<Encoder, telemetry>): the lean modes
// learn bit for bit as telemetry::full does (table, ρ, saturations,
// actions), keep the counters they promise and never write last(). Also
// the agent's cached q16 ρ: rho() is rho_raw() rounded after every write.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {

using full_controller = controller<three_signal_encoder, telemetry::full>;
using counters_controller = controller<three_signal_encoder, telemetry::counters>;
using none_controller = controller<three_signal_encoder, telemetry::none>;

static_assert(std::is_same_v<full_controller, paper_controller>, "full is the default");
static_assert(counters_controller::telemetry_mode == telemetry::counters);
static_assert(sizeof(counters_controller) == sizeof(paper_controller), "same object layout");

full_controller g_full;
counters_controller g_counters;
none_controller g_none;

constexpr int run_steps = 3000;
action g_actions[3][run_steps];

// True when the two tables hold the same raw values.
bool same_table(const agent& a, const agent& b) {
  return a.table_entries() == b.table_entries() &&
         std::memcmp(a.table(), b.table(), a.table_entries() * sizeof(q16)) == 0;
}

// True when `r` is a default step_record (what reset() leaves).
bool untouched(const step_record& r) {
  const step_record d{};
  return r.kind == d.kind && r.state == d.state && r.phi == d.phi && r.bump == d.bump && r.updated == d.updated &&
         r.prev_state == d.prev_state && r.prev_action == d.prev_action && r.reward == d.reward &&
         r.weighted_reward == d.weighted_reward && r.phi_used == d.phi_used && r.rho_updated == d.rho_updated &&
         r.act == d.act && r.explored == d.explored && r.greedy == d.greedy && r.rho == d.rho;
}

// A mixed run on the toy world: teach, learn, eval and episode resets, the
// actions stored in out[0, run_steps).
template <class C>
void mixed_run(C& c, const agent_config& cfg, action* out) {
  c.reset();
  REQUIRE(c.configure(cfg) == status::ok);
  test::toy_world w(777);
  for (int i = 0; i < run_steps; ++i) {
    const observation o = w.observe();
    action a = action::forward;
    if (i < 500 || i % 97 == 3) {
      a = c.teach_step(o, test::toy_world::teacher(o));
    } else if (i % 13 == 5) {
      a = c.eval_step(o);
    } else {
      a = c.learn_step(o);
    }
    if (i % 311 == 0) c.reset_episode();
    out[i] = a;
    w.apply(a);
  }
}

}  // namespace

TEST_CASE("every telemetry mode learns the golden scenario bit for bit", "[core][telemetry]") {
  static action full_acts[test::golden_total_steps];
  int differing = 0;
  test::run_golden_scenario(g_full, test::golden_config(), [](int i, const observation&, action a) { full_acts[i] = a; });
  test::run_golden_scenario(g_counters, test::golden_config(),
                            [&](int i, const observation&, action a) { differing += a != full_acts[i] ? 1 : 0; });
  test::run_golden_scenario(g_none, test::golden_config(),
                            [&](int i, const observation&, action a) { differing += a != full_acts[i] ? 1 : 0; });
  CHECK(differing == 0);
  CHECK(g_full.table_crc() == test::golden_table_crc);
  CHECK(g_counters.table_crc() == test::golden_table_crc);
  CHECK(g_none.table_crc() == test::golden_table_crc);
  CHECK(g_counters.rho_raw().raw == test::golden_rho_raw);
  CHECK(g_none.rho_raw().raw == test::golden_rho_raw);
  CHECK(g_counters.saturations() == g_full.saturations());
  CHECK(g_none.saturations() == g_full.saturations());

  // counters: every counter as in full; none: updates only.
  const agent_counters& f = g_full.counters();
  const agent_counters& c = g_counters.counters();
  const agent_counters& n = g_none.counters();
  CHECK(f.steps == test::golden_total_steps);
  CHECK(f.explorations > 0);
  CHECK(f.rho_updates > 0);
  CHECK(c.steps == f.steps);
  CHECK(c.updates == f.updates);
  CHECK(c.explorations == f.explorations);
  CHECK(c.rho_updates == f.rho_updates);
  CHECK(c.bumps == f.bumps);
  CHECK(n.updates == f.updates);
  CHECK(n.steps == 0);
  CHECK(n.explorations == 0);
  CHECK(n.rho_updates == 0);
  CHECK(n.bumps == 0);

  // Only full writes the step record.
  CHECK_FALSE(untouched(g_full.last()));
  CHECK(untouched(g_counters.last()));
  CHECK(untouched(g_none.last()));
}

TEST_CASE("telemetry modes agree on every algorithm and option", "[core][telemetry]") {
  const algorithm algos[] = {algorithm::r,         algorithm::rprime, algorithm::q,
                             algorithm::qprime,    algorithm::diffq,  algorithm::diffqprime};
  for (const algorithm algo : algos) {
    for (int variant = 0; variant < 3; ++variant) {
      agent_config cfg;
      cfg.algo = algo;
      cfg.seed = 31 + static_cast<std::uint32_t>(variant);
      cfg.epsilon = q_lit<30>(0.3);
      if (variant >= 1) {
        cfg.phi = phi_source::acted;
        cfg.phi_power = 2;
        cfg.rho_init = q16::from_int(40);
      }
      if (variant == 2) {
        cfg.beta_anneal = 500;
        cfg.r.beta = q_lit<30>(0.05);
        cfg.rewards.bump = q16::from_int(-1000);
      }
      CAPTURE(to_string(algo), variant);
      mixed_run(g_full, cfg, g_actions[0]);
      mixed_run(g_counters, cfg, g_actions[1]);
      mixed_run(g_none, cfg, g_actions[2]);
      CHECK(std::memcmp(g_actions[0], g_actions[1], sizeof g_actions[0]) == 0);
      CHECK(std::memcmp(g_actions[0], g_actions[2], sizeof g_actions[0]) == 0);
      CHECK(same_table(g_full, g_counters));
      CHECK(same_table(g_full, g_none));
      CHECK(g_counters.rho_raw() == g_full.rho_raw());
      CHECK(g_none.rho_raw() == g_full.rho_raw());
      CHECK(g_counters.saturations() == g_full.saturations());
      CHECK(g_none.saturations() == g_full.saturations());
      CHECK(g_counters.counters().updates == g_full.counters().updates);
      CHECK(g_counters.counters().rho_updates == g_full.counters().rho_updates);
      CHECK(g_counters.counters().explorations == g_full.counters().explorations);
      CHECK(g_none.counters().updates == g_full.counters().updates);
      CHECK(g_full.counters().updates > 2000);
    }
  }
}

TEST_CASE("a lean controller saves and loads the same policy image", "[core][telemetry]") {
  test::run_golden_scenario(g_full, test::golden_config(), [](int, const observation&, action) {});
  test::run_golden_scenario(g_counters, test::golden_config(), [](int, const observation&, action) {});
  static std::uint8_t a[image_size_max<three_signal_encoder>()];
  static std::uint8_t b[image_size_max<three_signal_encoder>()];
  const auto na = save_image(g_full, 7, a, sizeof a);
  const auto nb = save_image(g_counters, 7, b, sizeof b);
  REQUIRE(na.ok());
  REQUIRE(nb.ok());
  REQUIRE(na.value() == nb.value());
  CHECK(std::memcmp(a, b, na.value()) == 0);

  g_none.reset();
  REQUIRE(load_image(g_none, b, nb.value()) == status::ok);
  CHECK(g_none.table_crc() == test::golden_table_crc);
  CHECK(g_none.rho_raw().raw == test::golden_rho_raw);
}

namespace {
// ρ rounded to q16 from its accumulator.
q16 rounded(const agent& a) { return q16::from_raw(static_cast<std::int32_t>(detail::shift_round(a.rho_raw().raw, 16))); }
fuzzy_controller<three_signal_encoder> g_fuzzy;
}  // namespace

TEST_CASE("rho() is rho_raw() rounded after every write of rho", "[core][telemetry]") {
  const algorithm algos[] = {algorithm::r, algorithm::rprime, algorithm::diffq, algorithm::diffqprime};
  for (const algorithm algo : algos) {
    CAPTURE(to_string(algo));
    agent_config cfg;
    cfg.algo = algo;
    cfg.rho_init = q16::from_raw(-12345678);  // configure() on a fresh agent
    cfg.r.beta = q_lit<30>(0.05);
    g_full.reset();
    g_fuzzy.reset();
    REQUIRE(g_full.configure(cfg) == status::ok);
    REQUIRE(g_fuzzy.configure(cfg) == status::ok);
    CHECK(g_full.rho() == cfg.rho_init);
    CHECK(g_fuzzy.rho() == cfg.rho_init);
    test::toy_world w(5);
    int wrong = 0;
    for (int i = 0; i < 1500; ++i) {
      const observation o = w.observe();
      const action a = i < 300 ? g_full.teach_step(o, test::toy_world::teacher(o)) : g_full.learn_step(o);
      (void)(i < 300 ? g_fuzzy.teach_step(o, test::toy_world::teacher(o)) : g_fuzzy.learn_step(o));
      wrong += g_full.rho() != rounded(g_full) || g_full.last().rho != g_full.rho() ? 1 : 0;
      wrong += g_fuzzy.rho() != rounded(g_fuzzy) || g_fuzzy.last().rho != g_fuzzy.rho() ? 1 : 0;
      w.apply(a);
    }
    CHECK(wrong == 0);
    CHECK(g_full.counters().rho_updates > 100);
    CHECK(g_fuzzy.counters().rho_updates > 100);

    // An image load replaces ρ; reset() returns it to ρ0.
    static std::uint8_t image[image_size_max<three_signal_encoder>()];
    const auto n = save_image(g_full, 1, image, sizeof image);
    REQUIRE(n.ok());
    g_none.reset();
    REQUIRE(g_none.configure(cfg) == status::ok);
    REQUIRE(load_image(g_none, image, n.value()) == status::ok);
    CHECK(g_none.rho_raw() == g_full.rho_raw());
    CHECK(g_none.rho() == g_full.rho());
    g_none.reset();
    CHECK(g_none.rho() == cfg.rho_init);
    CHECK(g_none.rho() == rounded(g_none));
  }
}
