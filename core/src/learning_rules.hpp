// The learning rules: one struct per rule family, each the only place its
// update is written (not installed). Both steps run them: the crisp step
// (agent_step.hpp) over one state of weight 1, the interpolated step
// (interpolating_agent.cpp) over a fuzzy state. A rule sees the table
// through a view V, which gives
//   q16  V::value()            V(s, a) before the update
//   q16  V::next_max()         max_b V(s', b) before the update
//   void V::add(d, sat)        Q(s_i, a) += round(d·w_i) for every state
//                              s_i of s (d: a q16_sum; w = 1 when crisp)
//   bool V::greedy_after()     V(s, a) == max_b V(s, b), after the update
//   q16  V::max_after()        max_b V(s, b), after greedy_after()
//   q16  V::next_max_after()   max_b V(s', b), after the update
// and the step passes r' (the reward, φ-weighted by the primed forms), ρ
// and the annealing clock in a rule_io. Everything is integer; a rule
// clamps only where it narrows to q16 (counted in `sat`).
//
// Adding a rule: a struct below with `kind`, `hot`, describe_invalid()
// and update(), listed in `all_rules`; its rule_kind, algorithm values and
// algorithms[] rows in agent.hpp (docs/CORE.md, "Adding a learner").
#pragma once

#include <cstdint>
#include <limits>

#include "agent_math.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fixed.hpp"

namespace rprime::core::rules {

using q16_sum = q32_sum<16>;

// What a rule reads and writes besides the table.
struct rule_io {
  q16 rp{};                // r', the reward the update uses
  q16 rho16{};             // ρ rounded to q16, before the update
  acc32 rho{};             // ρ; a rule that moves it writes it here
  std::uint32_t updates = 0;  // table updates since reset() (the annealing clock)
};

// R and R' (Faria & Romero Fig. 2):
//   R(s,a) += α (r' − ρ + max R(s') − R(s,a));
//   then, if a is greedy in s after that update,
//   ρ += β_t (r' − ρ + max R(s') − max R(s)), both maxima after the update,
// β_t = β / (1 + t/τ) (agent_config::beta_anneal). Returns: ρ moved.
struct r_rule {
  static constexpr rule_kind kind = rule_kind::r;
  static constexpr bool hot = true;  // the paper's rule: inlined into the crisp step

  static constexpr const char* describe_invalid(const agent_config& c, bool /*active*/) {
    if (c.r.beta.raw <= 0 || c.r.beta.raw > q30::one_raw) return "beta must be in (0, 1]";
    return nullptr;
  }

  template <class V>
  [[gnu::always_inline]] static bool update(V& v, const agent_config& c, rule_io& io, saturation_counter& sat) {
    v.add(mul(q16_sum{io.rp} - io.rho16 + v.next_max() - v.value(), c.alpha), sat);
    if (!v.greedy_after()) return false;
    const q16 term = (q16_sum{io.rp} - io.rho16 + v.next_max_after() - v.max_after()).saturate(sat);
    io.rho = detail::rho_add(io.rho, mul_acc(term, detail::annealed(c.r.beta, c.beta_anneal, io.updates)), sat);
    return true;
  }
};

// Q and Q' (Watkins): Q(s,a) += α (r' + γ max Q(s') − Q(s,a)). ρ is not
// used. Returns false (ρ never moves).
struct q_rule {
  static constexpr rule_kind kind = rule_kind::q;
  static constexpr bool hot = false;

  // γ in [0, 0.95] and max|r| / (1 − γ) <= max_abs_q, checked for Q only.
  static constexpr const char* describe_invalid(const agent_config& c, bool active) {
    if (!active) return nullptr;
    if (c.q.gamma.raw < 0 || c.q.gamma > max_gamma) return "gamma must be in [0, 0.95] for Q-learning";
    // max|r| / (1 - gamma) <= max_abs_q, in integers: q16 * 2^30 vs q16 * q30.
    const std::int64_t lhs = std::int64_t{c.rewards.max_abs().raw} << 30;
    const std::int64_t rhs = std::int64_t{max_abs_q} * q16::one_raw * (q30::one_raw - c.q.gamma.raw);
    if (lhs > rhs) return "max |reward| / (1 - gamma) exceeds 30000: Q values would not fit";
    return nullptr;
  }

  template <class V>
  [[gnu::always_inline]] static bool update(V& v, const agent_config& c, rule_io& io, saturation_counter& sat) {
    const q16 discounted = mul(v.next_max(), c.q.gamma, sat);  // never clamps: γ < 1
    v.add(mul(q16_sum{io.rp} + discounted - v.value(), c.alpha), sat);
    return false;
  }
};

// Differential Q-learning, DiffQ and DiffQ' (Wan, Naik & Sutton 2021):
//   δ = r' − ρ + max Q(s') − Q(s,a);  Q(s,a) += α δ;  ρ += η α_t δ
// on every update, α_t = η α / (1 + t/τ). Returns true (ρ moved).
struct diffq_rule {
  static constexpr rule_kind kind = rule_kind::diffq;
  static constexpr bool hot = false;

  static constexpr const char* describe_invalid(const agent_config& c, bool /*active*/) {
    if (c.diffq.eta.raw <= 0 || c.diffq.eta.raw > q30::one_raw) return "eta must be in (0, 1]";
    return nullptr;
  }

  template <class V>
  [[gnu::always_inline]] static bool update(V& v, const agent_config& c, rule_io& io, saturation_counter& sat) {
    const q16_sum delta = q16_sum{io.rp} - io.rho16 + v.next_max() - v.value();
    v.add(mul(delta, c.alpha), sat);
    const q30 rate = detail::annealed(mul(c.diffq.eta, c.alpha, sat), c.beta_anneal, io.updates);
    io.rho = detail::rho_add(io.rho, mul_acc(delta.saturate(sat), rate), sat);
    return true;
  }
};

template <class... Rules>
struct rule_list {
  // The first describe_invalid() message of any rule for `c`, or nullptr.
  static constexpr const char* describe_invalid(const agent_config& c, rule_kind active) {
    const char* e = nullptr;
    ((e = e != nullptr ? e : Rules::describe_invalid(c, Rules::kind == active)), ...);
    return e;
  }
  // Runs the update of the rule `kind` on view v. Returns: ρ moved.
  template <class V>
  [[gnu::always_inline]] static bool update(rule_kind kind, V& v, const agent_config& c, rule_io& io,
                                            saturation_counter& sat) {
    bool moved = false;
    (void)((kind == Rules::kind ? (moved = run<Rules>(v, c, io, sat), true) : false) || ...);
    return moved;
  }

 private:
  template <class Rule, class V>
  [[gnu::always_inline]] static bool run(V& v, const agent_config& c, rule_io& io, saturation_counter& sat) {
    if constexpr (Rule::hot) {
      return Rule::update(v, c, io, sat);
    } else {
      // Copies, so that only they have their address taken: the hot rule's
      // path keeps v and io in registers.
      V cold_v = v;
      rule_io cold_io = io;
      const bool moved = run_cold<Rule>(&cold_v, c, &cold_io, sat);
      v = cold_v;
      io = cold_io;
      return moved;
    }
  }
  // Out of line: keeps the hot rule's registers free in the crisp step.
  template <class Rule, class V>
  [[gnu::noinline]] static bool run_cold(V* v, const agent_config& c, rule_io* io, saturation_counter& sat) {
    return Rule::update(*v, c, *io, sat);
  }
};

// Every rule, the hot one first (the dispatch tests them in this order).
using all_rules = rule_list<r_rule, q_rule, diffq_rule>;

}  // namespace rprime::core::rules
