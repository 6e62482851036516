// The update of the previous (s, a), shared by the three steps (not
// installed): the crisp step (agent_step.hpp), the interpolated step
// (interpolating_agent.cpp) and the shielded step (agent_shielded.cpp)
// differ only in the view of the table they give the rules. Here: the
// dispatch bits decided once per configuration (agent::rule_), the reward
// weighting r' = φ^k·r (agent::weighted), agent::apply_update, which runs
// the rule and keeps ρ, the counters and last() as every step does, and
// agent::update_previous, which decides whether a step updates and runs
// the two on the view that step builds.
// Integer-only.
#pragma once

#include <cstdint>

#include "agent_math.hpp"
#include "learning_rules.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fixed.hpp"

namespace rprime::core::detail {

// agent::rule_: what a step does for a configuration, decided once in
// configure() instead of on every step: three flag bits and, from bit 4,
// the rule_kind.
inline constexpr std::uint8_t rule_weighted = 1;    // R'/Q'/DiffQ': r' = φ^k r
inline constexpr std::uint8_t rule_phi_acted = 2;   // φ of s (phi_source::acted)
inline constexpr std::uint8_t rule_phi_power = 4;   // k > 1
inline constexpr unsigned rule_kind_shift = 4;
constexpr std::uint8_t rule_of(const agent_config& c) {
  const algorithm_info* info = find_algorithm(c.algo);
  unsigned r = 0;
  if (info->weighted) r |= rule_weighted;
  if (c.phi == phi_source::acted) r |= rule_phi_acted;
  if (c.phi_power > 1) r |= rule_phi_power;
  r |= static_cast<unsigned>(info->rule) << rule_kind_shift;
  return static_cast<std::uint8_t>(r);
}
static_assert(rule_of(agent_config{}) == rule_weighted, "agent::rule_'s initial value is the default configuration's");
// The rule family of dispatch bits `rule`.
constexpr rule_kind rule_kind_of(unsigned rule) { return static_cast<rule_kind>(rule >> rule_kind_shift); }

}  // namespace rprime::core::detail

namespace rprime::core {

// r' = φ^k·r for the weighted rules: φ of s' (phi) or of s (prev_phi_),
// to the power k when rule_phi_power is set, stored in phi_used; r itself
// (phi_used = 1) otherwise. Never saturates (φ^k is in [0, 1]).
inline q16 agent::weighted(unsigned rule, q16 r, q16 phi, q16& phi_used) {
  phi_used = q16::one();
  if ((rule & detail::rule_weighted) == 0) return r;
  phi_used = phi;
  if ((rule & (detail::rule_phi_acted | detail::rule_phi_power)) != 0) {  // one test for the paper's φ'
    if ((rule & detail::rule_phi_acted) != 0) phi_used = prev_phi_;
    if ((rule & detail::rule_phi_power) != 0) phi_used = detail::phi_pow(phi_used, config_.phi_power, sat_);
  }
  return mul_unit(r, phi_used, sat_);
}

template <bool Count, bool Record, class MakeView>
inline void agent::update_previous(step_kind kind, bool bump, q16 phi, MakeView make_view) {
  if (has_prev_ && kind != step_kind::eval) {
    const q16 r = reward_of_previous(bump);
    q16 phi_used;
    const q16 rp = weighted(rule_, r, phi, phi_used);
    auto view = make_view();
    apply_update<Count, Record>(view, rule_, r, rp, phi_used);
  } else if constexpr (Record) {
    detail::record_no_update(last_);
  }
}

template <bool Count, bool Record, class View>
inline void agent::apply_update(View& v, unsigned rule, q16 r, q16 rp, q16 phi_used) {
  rules::rule_io io{rp, rho16_, rho_, counters_.updates};
  const bool rho_updated = rules::all_rules::update(detail::rule_kind_of(rule), v, config_, io, sat_);
  if (rho_updated) {
    set_rho(io.rho);
    if constexpr (Count) ++counters_.rho_updates;
  }
  ++counters_.updates;
  if constexpr (Record) detail::record_update(last_, prev_state_, prev_action_, r, rp, phi_used, rho_updated);
}

}  // namespace rprime::core
