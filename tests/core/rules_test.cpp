// The learning rules are written once: the interpolated step over a fuzzy
// state of one neighbour with weight 1 is the crisp step, bit for bit, for
// every registered algorithm and option (table, ρ, saturations, actions,
// counters). The crisp fuzzy state comes from an encoder written against
// the state_encoder concept (a new encoder works with interpolation), and
// the algorithm registry agrees with the enum.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/interpolating_agent.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {

// The paper's encoder whose fuzzy state is always its crisp state, weight 1.
class crisp_fuzzy_encoder {
 public:
  static constexpr std::uint16_t state_count = three_signal_encoder::state_count;
  static constexpr std::uint16_t bump_state = three_signal_encoder::bump_state;
  static constexpr std::uint8_t signal_count = three_signal_encoder::signal_count;
  static constexpr std::uint8_t id = 200;

  [[nodiscard]] encoded_state encode(const observation& obs) const { return inner_.encode(obs); }
  [[nodiscard]] state_phi encode_state(const observation& obs) const { return inner_.encode_state(obs); }
  std::uint8_t neighbours(const observation& obs, std::uint8_t /*keep*/, fuzzy_neighbour* out) const {
    out[0] = fuzzy_neighbour{inner_.encode_state(obs).state, q16::one()};
    return 1;
  }
  [[nodiscard]] const fuzzy_encoder& fuzzy() const { return inner_.fuzzy(); }
  status configure(const band_config& c) { return inner_.configure(c); }

 private:
  three_signal_encoder inner_{};
};
static_assert(state_encoder<crisp_fuzzy_encoder>);

controller<three_signal_encoder> g_crisp;
fuzzy_controller<crisp_fuzzy_encoder> g_fuzzy;

bool same_table(const agent& a, const agent& b) {
  return a.table_entries() == b.table_entries() &&
         std::memcmp(a.table(), b.table(), a.table_entries() * sizeof(q16)) == 0;
}

// Steps both controllers on the same observations (teach, learn, eval,
// episode resets); returns the number of steps whose actions differ.
int run_both(const agent_config& cfg, std::uint32_t seed) {
  g_crisp.reset();
  g_fuzzy.reset();
  REQUIRE(g_crisp.configure(cfg) == status::ok);
  REQUIRE(g_fuzzy.configure(cfg) == status::ok);
  test::toy_world w(seed);
  int differing = 0;
  for (int i = 0; i < 4000; ++i) {
    const observation o = w.observe();
    action a = action::forward;
    action b = action::forward;
    if (i < 600 || i % 89 == 7) {
      a = g_crisp.teach_step(o, test::toy_world::teacher(o));
      b = g_fuzzy.teach_step(o, test::toy_world::teacher(o));
    } else if (i % 17 == 3) {
      a = g_crisp.eval_step(o);
      b = g_fuzzy.eval_step(o);
    } else {
      a = g_crisp.learn_step(o);
      b = g_fuzzy.learn_step(o);
    }
    if (i % 401 == 0) {
      g_crisp.reset_episode();
      g_fuzzy.reset_episode();
    }
    differing += a != b ? 1 : 0;
    w.apply(a);
  }
  return differing;
}

}  // namespace

TEST_CASE("a one-neighbour interpolated step is the crisp step, for every algorithm", "[core][rules]") {
  for (const algorithm_info& info : algorithms) {
    for (int variant = 0; variant < 4; ++variant) {
      agent_config cfg;
      cfg.algo = info.algo;
      cfg.alpha = q_lit<30>(0.3);
      cfg.epsilon = q_lit<30>(0.2);
      cfg.r.beta = q_lit<30>(0.05);
      cfg.seed = 11u + static_cast<std::uint32_t>(variant);
      if (variant == 1) {
        cfg.phi = phi_source::acted;
        cfg.phi_power = 2;
      }
      if (variant == 2) {
        cfg.rho_init = q16::from_int(3);
        cfg.beta_anneal = 500;
      }
      if (variant == 3) cfg.rewards.bump = q16::from_int(-1000);  // large deltas
      INFO(info.name << " variant " << variant);
      CHECK(run_both(cfg, 900u + static_cast<std::uint32_t>(variant)) == 0);
      CHECK(same_table(g_crisp, g_fuzzy));
      CHECK(g_crisp.rho_raw() == g_fuzzy.rho_raw());
      CHECK(g_crisp.saturations() == g_fuzzy.saturations());
      CHECK(g_crisp.counters().updates == g_fuzzy.counters().updates);
      CHECK(g_crisp.counters().rho_updates == g_fuzzy.counters().rho_updates);
      CHECK(g_crisp.counters().explorations == g_fuzzy.counters().explorations);
      CHECK(g_fuzzy.neighbour_count() == 1);
      if (info.rule != rule_kind::q) CHECK(g_crisp.counters().rho_updates > 0);
    }
  }
}

TEST_CASE("the algorithm registry names every algorithm once", "[core][rules]") {
  for (std::uint8_t v = 0; v < 6; ++v) {
    const algorithm_info* info = find_algorithm(static_cast<algorithm>(v));
    REQUIRE(info != nullptr);
    CHECK(static_cast<std::uint8_t>(info->algo) == v);
    CHECK(find_algorithm(info->name) == info);
    CHECK(std::strcmp(to_string(info->algo), info->name) == 0);
    CHECK(validate([&] {
            agent_config c;
            c.algo = info->algo;
            return c;
          }()) == status::ok);
  }
  CHECK(find_algorithm(static_cast<algorithm>(6)) == nullptr);
  CHECK(find_algorithm("") == nullptr);
  CHECK(find_algorithm("rprim") == nullptr);
  CHECK(find_algorithm("rprimee") == nullptr);
  CHECK(std::strcmp(to_string(static_cast<algorithm>(6)), "?") == 0);
  CHECK(find_algorithm("diffqprime")->rule == rule_kind::diffq);
  CHECK(find_algorithm("qprime")->weighted);
  CHECK_FALSE(find_algorithm("q")->weighted);
}

TEST_CASE("each rule validates its own parameter", "[core][rules]") {
  agent_config c;
  c.r.beta = q30{};
  CHECK(std::strcmp(describe_invalid(c), "beta must be in (0, 1]") == 0);
  c = agent_config{};
  c.algo = algorithm::q;
  c.q.gamma = q30::from_ratio(96, 100);
  CHECK(std::strcmp(describe_invalid(c), "gamma must be in [0, 0.95] for Q-learning") == 0);
  c.algo = algorithm::rprime;  // γ is the Q rule's: R ignores it
  CHECK(describe_invalid(c) == nullptr);
  c = agent_config{};
  c.diffq.eta = q30{};
  CHECK(std::strcmp(describe_invalid(c), "eta must be in (0, 1]") == 0);
}
