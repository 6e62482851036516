// agent::step_shielded: the crisp step over the allowed actions only (see
// agent.hpp). The rules are agent_step.hpp's (r_update, q_update,
// diffq_update); what differs is the masked maximum, the masked choice and
// the decaying ε. Integer-only, no division.
#include "agent_math.hpp"
#include "agent_step.hpp"
#include "rprime/core/agent.hpp"

namespace rprime::core {
namespace {

// The largest value of a row among the actions in `allowed` (non-empty).
constexpr q16 masked_max(const q16* row, unsigned allowed) {
  std::int32_t best = std::numeric_limits<std::int32_t>::min();
  for (unsigned a = 0; a < action_count; ++a) {
    if (((allowed >> a) & 1u) != 0 && row[a].raw > best) best = row[a].raw;
  }
  return q16::from_raw(best);
}

}  // namespace

action agent::step_shielded(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher,
                            std::uint8_t allowed) {
  check_teacher(teacher);
  if (state >= state_count_) panic("rprime::core::agent: encoded state out of range for this table");
  const unsigned mask = allowed & 0xFu;
  if (mask == 0) panic("rprime::core::agent: the shield allows no action");
  ++counters_.steps;
  if (bump) ++counters_.bumps;
  q16* const next_row = table_ + std::size_t{state} * action_count;
  step_record& rec = last_;

  if (has_prev_ && kind != step_kind::eval) {
    const q16 r = bump ? config_.rewards.bump : reward_of_[index_of(prev_action_)];
    q16 phi_used = q16::one();
    q16 rp = r;
    const unsigned rule = rule_;
    if ((rule & rule_weighted) != 0) {
      phi_used = (rule & rule_phi_acted) != 0 ? prev_phi_ : phi;
      if ((rule & rule_phi_power) != 0) phi_used = detail::phi_pow(phi_used, config_.phi_power);
      rp = weight_reward(r, phi_used, sat_);
    }
    q16* const prev_row = table_ + std::size_t{prev_state_} * action_count;
    q16& cell = prev_row[index_of(prev_action_)];
    const q16 next_max = masked_max(next_row, mask);
    bool rho_updated = false;
    if ((rule & (rule_q | rule_diffq)) == 0) {  // R/R' (Fig. 2) over the allowed actions
      cell = q16{r_update(cell.raw, rp.raw, rho16_.raw, next_max.raw, config_.alpha, sat_)};
      const q16 cur_max = masked_max(prev_row, prev_allowed_);
      if (cell == cur_max) {
        const q16 after = masked_max(next_row, mask);
        const std::int64_t term = std::int64_t{rp.raw} - rho16_.raw + after.raw - cur_max.raw;
        const q30 beta =
            (rule & rule_annealed) == 0 ? config_.beta
                                        : detail::annealed(config_.beta, config_.beta_anneal, counters_.updates);
        set_rho(detail::rho_add(rho_, detail::rho_step(term, beta, sat_), sat_));
        rho_updated = true;
      }
    } else if ((rule & rule_q) != 0) {
      q_update(cell, rp, next_max, config_, sat_);
    } else {
      diffq_update(cell, rp, next_max, rho_, counters_.updates, config_, sat_);
      set_rho(rho_);
      rho_updated = true;
    }
    if (rho_updated) ++counters_.rho_updates;
    ++counters_.updates;
    detail::record_update(rec, prev_state_, prev_action_, r, rp, phi_used, rho_updated);
  } else {
    detail::record_no_update(rec);
  }

  // Choice in s' among the allowed actions, with the crisp step's draws.
  const std::uint32_t u_explore = explore_rng_.next();
  const std::uint32_t u_action = action_rng_.next();
  const std::uint32_t u_tie = tie_rng_.next();
  const q16 best = masked_max(next_row, mask);
  const unsigned tied =
      detail::tied_mask(next_row[0].raw, next_row[1].raw, next_row[2].raw, next_row[3].raw, best.raw) & mask;
  const unsigned greedy = detail::greedy_of(tied, u_tie);
  const bool explore = detail::explores(kind, u_explore, q30::from_raw(epsilon_now_));
  action act = detail::chosen(kind, explore, teacher, greedy, u_action);
  if (explore && ((mask >> index_of(act)) & 1u) == 0) act = static_cast<action>(greedy);
  if (explore) ++counters_.explorations;
  if (kind == step_kind::learn && epsilon_left_ > 0) {
    epsilon_now_ -= epsilon_drop_;
    --epsilon_left_;
  }
  detail::record_choice(rec, kind, state, phi, bump, act, explore, tied, rho16_);

  prev_state_ = state;
  prev_action_ = act;
  prev_phi_ = phi;
  prev_allowed_ = static_cast<std::uint8_t>(mask);
  has_prev_ = true;
  return act;
}

}  // namespace rprime::core
