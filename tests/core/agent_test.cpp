// R, R', Q and Q' updates worked by hand for consecutive steps, the
// greedy/ρ rule, ε-greedy choice, tie-breaking, configuration validation.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
using test::es;
const q16 one = q16::one();
const q16 three_quarters = q16::from_ratio(3, 4);
const q16 half = q16::from_ratio(1, 2);

q16 v(double x) { return q16::from_double(x); }

agent_config hand_config(algorithm algo) {
  agent_config c;
  c.algo = algo;
  c.alpha = q30::from_ratio(1, 2);
  c.r.beta = q30::from_ratio(1, 4);
  c.q.gamma = q30::from_ratio(1, 2);
  c.epsilon = q30{};
  return c;
}

// The hand-worked scenario: states 5 -> 10 -> bump(64) -> 5 -> 10 with the
// teacher's actions forward, spin_left, backward, forward.
void run_scenario(paper_controller& c, step_record out[5]) {
  const encoded_state seq[5] = {es(5, one), es(10, three_quarters), es(64, half, true), es(5, one), es(10, one)};
  const action acts[5] = {action::forward, action::spin_left, action::backward, action::forward, action::spin_right};
  for (int i = 0; i < 5; ++i) {
    CHECK(c.teach(seq[i], acts[i]) == acts[i]);
    out[i] = c.last();
  }
}
}  // namespace

TEST_CASE("R' updates worked by hand (phi of the state reached)", "[core][agent]") {
  static paper_controller c;
  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::rprime)) == status::ok);
  step_record r[5];
  run_scenario(c, r);

  CHECK_FALSE(r[0].updated);  // nothing to reward yet
  // Step 1: forward from 5 reached 10 with φ 0.75: r' = 75.
  //   R(5,f) = 0 + 0.5 (75 - 0 + 0 - 0) = 37.5; greedy (37.5 is the row max):
  //   ρ = 0 + 0.25 (75 - 0 + 0 - 37.5) = 9.375.
  CHECK(r[1].updated);
  CHECK(r[1].reward == v(100));
  CHECK(r[1].phi_used == three_quarters);
  CHECK(r[1].weighted_reward == v(75));
  CHECK(r[1].rho_updated);
  CHECK(r[1].rho == v(9.375));
  // Step 2: spin_left from 10 bumped (φ 0.5): r = -700, r' = -350.
  //   R(10,L) = 0.5 (-350 - 9.375 + 0 - 0) = -179.6875; not the row max: ρ stays.
  CHECK(r[2].reward == v(-700));
  CHECK(r[2].weighted_reward == v(-350));
  CHECK_FALSE(r[2].rho_updated);
  CHECK(r[2].rho == v(9.375));
  CHECK(c.value(10, action::spin_left) == v(-179.6875));
  // Step 3: backward from 64 reached 5 (φ 1): r' = -50.
  //   R(64,B) = 0.5 (-50 - 9.375 + 37.5 - 0) = -10.9375; not greedy.
  CHECK(r[3].weighted_reward == v(-50));
  CHECK_FALSE(r[3].rho_updated);
  CHECK(c.value(64, action::backward) == v(-10.9375));
  // Step 4: forward from 5 reached 10 (φ 1): r' = 100.
  //   R(5,f) = 37.5 + 0.5 (100 - 9.375 + 0 - 37.5) = 64.0625; greedy:
  //   ρ = 9.375 + 0.25 (100 - 9.375 + 0 - 64.0625) = 16.015625.
  CHECK(r[4].rho_updated);
  CHECK(c.value(5, action::forward) == v(64.0625));
  CHECK(c.rho() == v(16.015625));
  CHECK(c.rho_raw().raw == (std::int64_t{16015625} << 32) / 1000000);
  CHECK(c.counters().updates == 4);
  CHECK(c.counters().rho_updates == 2);
  CHECK(c.counters().bumps == 1);
  CHECK(c.saturations() == 0);
}

TEST_CASE("R updates worked by hand (no phi weighting)", "[core][agent]") {
  static paper_controller c;
  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::r)) == status::ok);
  step_record r[5];
  run_scenario(c, r);
  // 1: R(5,f) = 50, greedy, ρ = 0.25 (100 - 50) = 12.5
  CHECK(r[1].weighted_reward == v(100));
  CHECK(r[1].phi_used == one);
  CHECK(r[1].rho == v(12.5));
  // 2: R(10,L) = 0.5 (-700 - 12.5) = -356.25, not greedy
  CHECK(c.value(10, action::spin_left) == v(-356.25));
  CHECK(r[2].rho == v(12.5));
  // 3: R(64,B) = 0.5 (-50 - 12.5 + 50) = -6.25, not greedy
  CHECK(c.value(64, action::backward) == v(-6.25));
  CHECK_FALSE(r[3].rho_updated);
  // 4: R(5,f) = 50 + 0.5 (100 - 12.5 + 0 - 50) = 68.75, greedy,
  //    ρ = 12.5 + 0.25 (100 - 12.5 + 0 - 68.75) = 17.1875
  CHECK(c.value(5, action::forward) == v(68.75));
  CHECK(c.rho() == v(17.1875));
}

TEST_CASE("R' with phi of the state acted in", "[core][agent]") {
  static paper_controller c;
  c.reset();
  agent_config cfg = hand_config(algorithm::rprime);
  cfg.phi = phi_source::acted;
  REQUIRE(c.configure(cfg) == status::ok);
  step_record r[5];
  run_scenario(c, r);
  CHECK(r[1].phi_used == one);             // acted in 5 (φ 1)
  CHECK(r[1].weighted_reward == v(100));
  CHECK(r[2].phi_used == three_quarters);  // acted in 10 (φ 0.75): r' = -525
  CHECK(r[2].weighted_reward == v(-525));
  CHECK(r[3].phi_used == half);            // acted in the bump state (φ 0.5): r' = -25
  CHECK(r[3].weighted_reward == v(-25));
}

TEST_CASE("Q' and Q updates worked by hand", "[core][agent]") {
  static paper_controller c;
  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::qprime)) == status::ok);
  step_record r[5];
  run_scenario(c, r);
  // 1: Q(5,f) = 0.5 (75 + 0.5*0 - 0) = 37.5
  // 2: Q(10,L) = 0.5 (-350 + 0) = -175
  // 3: Q(64,B) = 0.5 (-50 + 0.5*37.5) = -15.625
  // 4: Q(5,f) = 37.5 + 0.5 (100 + 0 - 37.5) = 68.75
  CHECK(c.value(10, action::spin_left) == v(-175));
  CHECK(c.value(64, action::backward) == v(-15.625));
  CHECK(c.value(5, action::forward) == v(68.75));
  CHECK(c.rho_raw().raw == 0);  // ρ is not used by Q-learning
  for (const auto& s : r) CHECK_FALSE(s.rho_updated);

  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::q)) == status::ok);
  run_scenario(c, r);
  // 1: 50; 2: 0.5 (-700) = -350; 3: 0.5 (-50 + 25) = -12.5; 4: 50 + 0.5 (100 - 50) = 75
  CHECK(c.value(10, action::spin_left) == v(-350));
  CHECK(c.value(64, action::backward) == v(-12.5));
  CHECK(c.value(5, action::forward) == v(75));
}

TEST_CASE("rho moves only on greedy steps, tested after the update", "[core][agent]") {
  static paper_controller c;
  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::r)) == status::ok);
  // Make spin_right the best action in state 3 by teaching it a reward.
  c.teach(es(3, one), action::spin_right);
  c.teach(es(7, one), action::forward);  // R(3,R) = 0.5*50 = 25, greedy: ρ = 0.25 (50 - 25) = 6.25
  REQUIRE(c.rho() == v(6.25));
  // Backward from 3 ends far below the max: no ρ change.
  c.reset_episode();
  c.teach(es(3, one), action::backward);
  c.teach(es(7, one), action::forward);
  CHECK_FALSE(c.last().rho_updated);
  CHECK(c.rho() == v(6.25));
  // An action that was NOT the max before the update but is after it
  // counts as greedy (Fig. 2 tests after the update).
  c.reset_episode();
  c.teach(es(3, one), action::forward);
  c.teach(es(7, one), action::forward);  // R(3,F) = 0.5 (100 - 6.25 + 0 - 0) = 46.875 > 25
  CHECK(c.value(3, action::forward) == v(46.875));
  CHECK(c.last().rho_updated);
}

TEST_CASE("reset_episode forgets the previous state and action", "[core][agent]") {
  static paper_controller c;
  c.reset();
  c.teach(es(1, one), action::forward);
  c.reset_episode();
  c.teach(es(2, one), action::forward);
  CHECK_FALSE(c.last().updated);
  CHECK(c.counters().updates == 0);
  CHECK(c.value(1, action::forward) == q16{});
}

TEST_CASE("greedy choice picks the maximum and ties are broken by the tie stream", "[core][agent]") {
  static paper_controller c;
  c.reset();
  agent_config cfg = hand_config(algorithm::r);
  REQUIRE(c.configure(cfg) == status::ok);
  // With an all-zero row every action ties: over many eval steps all four appear.
  int counts[4]{};
  for (int i = 0; i < 400; ++i) counts[static_cast<int>(c.evaluate(es(20, one)))]++;
  for (int n : counts) CHECK(n > 50);
  CHECK(c.counters().updates == 0);
  // A unique maximum is always chosen, in learn (ε = 0) and eval.
  c.teach(es(20, one), action::spin_left);
  c.teach(es(21, one), action::forward);  // R(20,L) = 25
  for (int i = 0; i < 50; ++i) {
    c.reset_episode();
    CHECK(c.evaluate(es(20, one)) == action::spin_left);
    c.reset_episode();
    CHECK(c.learn(es(20, one)) == action::spin_left);
    CHECK(c.last().greedy);
    CHECK_FALSE(c.last().explored);
  }
}

TEST_CASE("epsilon-greedy explores with probability epsilon", "[core][agent]") {
  static paper_controller c;
  c.reset();
  agent_config cfg;
  cfg.seed = 7;
  REQUIRE(c.configure(cfg) == status::ok);  // ε = 0.1
  int explored = 0;
  int actions[4]{};
  for (int i = 0; i < 20000; ++i) {
    c.reset_episode();  // no updates: the row stays all-zero
    const action a = c.learn(es(30, one));
    explored += c.last().explored ? 1 : 0;
    actions[static_cast<int>(a)]++;
  }
  CHECK(explored > 1800);
  CHECK(explored < 2200);
  CHECK(c.counters().explorations == static_cast<std::uint32_t>(explored));
  for (int n : actions) CHECK(n > 4500);

  cfg.epsilon = q30::one();  // always explore
  REQUIRE(c.configure(cfg) == status::ok);
  c.learn(es(30, one));
  CHECK(c.last().explored);
  cfg.epsilon = q30{};  // never
  REQUIRE(c.configure(cfg) == status::ok);
  for (int i = 0; i < 1000; ++i) {
    c.learn(es(30, one));
    CHECK_FALSE(c.last().explored);
  }
}

TEST_CASE("each stream draws once per step whatever the mode", "[core][agent]") {
  // Two controllers with the same seed: one teaches, one evaluates, then
  // both learn. The exploration decisions must coincide afterwards.
  static paper_controller a;
  static paper_controller b;
  a.reset();
  b.reset();
  agent_config cfg;
  cfg.seed = 99;
  cfg.epsilon = q30::from_ratio(1, 2);
  REQUIRE(a.configure(cfg) == status::ok);
  REQUIRE(b.configure(cfg) == status::ok);
  for (int i = 0; i < 37; ++i) {
    a.teach(es(static_cast<std::uint16_t>(i % 64), one), action::backward);
    b.evaluate(es(static_cast<std::uint16_t>((i * 7) % 64), one));
  }
  for (int i = 0; i < 200; ++i) {
    a.learn(es(40, one));
    b.learn(es(41, half));
    CHECK(a.last().explored == b.last().explored);
  }
}

TEST_CASE("agent configurations are validated with a reason", "[core][agent]") {
  CHECK(validate(agent_config{}) == status::ok);
  CHECK(describe_invalid(agent_config{}) == nullptr);
  agent_config c;
  c.alpha = q30{};
  CHECK(std::strstr(describe_invalid(c), "alpha") != nullptr);
  c = {};
  c.alpha = q30::from_ratio(3, 2);
  CHECK(validate(c) == status::invalid_argument);
  c = {};
  c.r.beta = q30::from_ratio(-1, 10);
  CHECK(std::strstr(describe_invalid(c), "beta") != nullptr);
  c = {};
  c.epsilon = q30::from_ratio(11, 10);
  CHECK(std::strstr(describe_invalid(c), "epsilon") != nullptr);
  c = {};
  c.algo = algorithm::q;
  c.q.gamma = q30::from_ratio(96, 100);
  CHECK(std::strstr(describe_invalid(c), "gamma") != nullptr);
  c.q.gamma = q30::from_ratio(95, 100);
  CHECK(validate(c) == status::ok);
  c.algo = algorithm::r;  // gamma is not checked for R-learning
  c.q.gamma = q30::from_ratio(99, 100);
  CHECK(validate(c) == status::ok);
  c = {};
  c.rewards.bump = q16::from_int(-1001);
  CHECK(std::strstr(describe_invalid(c), "reward") != nullptr);
  c = {};
  c.algo = algorithm::qprime;
  c.q.gamma = q30::from_ratio(95, 100);
  c.rewards.bump = q16::from_int(-1000);  // 1000 / 0.05 = 20000 fits
  CHECK(validate(c) == status::ok);
  c.algo = static_cast<algorithm>(9);
  CHECK(validate(c) == status::invalid_argument);

  static paper_controller p;
  p.reset();
  agent_config bad;
  bad.alpha = q30{};
  CHECK(p.configure(bad) == status::invalid_argument);
  CHECK(p.config() == agent_config{});
}

TEST_CASE("the paper controller fits its RAM budget", "[core][agent]") {
  STATIC_REQUIRE(sizeof(paper_controller) <= 1536);
  STATIC_REQUIRE(paper_controller::state_count == 65);
  static paper_controller c;
  CHECK(c.table_entries() == 260);
}
