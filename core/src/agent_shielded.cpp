// agent::step_shielded: the crisp step over the allowed actions only (see
// agent.hpp). The rules are learning_rules.hpp's, run over a view whose
// maxima are masked; what else differs is the masked choice and the
// decaying ε. Integer-only, no division.
#include "agent_math.hpp"
#include "agent_step.hpp"
#include "rprime/core/agent.hpp"

namespace rprime::core {
namespace {

// The largest value of a row among the actions in `allowed` (non-empty).
constexpr q16 masked_max(const q16* row, unsigned allowed) {
  q16 best = q16::min();
  for (unsigned a = 0; a < action_count; ++a) {
    if (((allowed >> a) & 1u) != 0 && row[a] > best) best = row[a];
  }
  return best;
}

// The rules' view (learning_rules.hpp) of one state with weight 1 whose
// maxima range over the allowed actions only: s' 's mask for max V(s'),
// s 's (the mask when a was taken) for the greedy test.
class shielded_view {
 public:
  shielded_view(const q16* prev_row, q16* cell, const q16* next_row, unsigned prev_mask, unsigned mask)
      : prev_row_(prev_row), next_row_(next_row), cell_(cell), prev_mask_(prev_mask), mask_(mask),
        next_max_(masked_max(next_row, mask)) {}

  [[nodiscard]] q16 value() const { return *cell_; }
  [[nodiscard]] q16 next_max() const { return next_max_; }
  void add(q32_sum<16> d, saturation_counter& sat) { *cell_ = (q32_sum<16>{*cell_} + d).saturate(sat); }
  bool greedy_after() {
    max_after_ = masked_max(prev_row_, prev_mask_);
    return *cell_ == max_after_;
  }
  [[nodiscard]] q16 max_after() const { return max_after_; }
  [[nodiscard]] q16 next_max_after() const { return masked_max(next_row_, mask_); }

 private:
  const q16* prev_row_;
  const q16* next_row_;
  q16* cell_;
  unsigned prev_mask_;
  unsigned mask_;
  q16 next_max_;
  q16 max_after_{};
};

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

  update_previous<true, true>(kind, bump, phi, [&] {
    q16* const prev_row = table_ + std::size_t{prev_state_} * action_count;
    return shielded_view(prev_row, &prev_row[index_of(prev_action_)], next_row, prev_allowed_, mask);
  });

  // Choice in s' among the allowed actions, with the crisp step's draws.
  const step_draws u = draw();
  const q16 best = masked_max(next_row, mask);
  const unsigned tied = detail::tied_mask(next_row, best) & mask;
  const unsigned greedy = detail::greedy_of(tied, u.tie);
  const bool explore = detail::explores(kind, u.explore, q30::from_raw(epsilon_now_));
  action act = detail::chosen(kind, explore, teacher, greedy, u.act);
  if (explore && ((mask >> index_of(act)) & 1u) == 0) act = static_cast<action>(greedy);
  if (explore) ++counters_.explorations;
  if (kind == step_kind::learn && epsilon_left_ > 0) {
    epsilon_now_ -= epsilon_drop_;
    --epsilon_left_;
  }
  detail::record_choice(last_, kind, state, phi, bump, act, explore, tied, rho16_);
  remember(state, phi, act);
  prev_allowed_ = static_cast<std::uint8_t>(mask);
  return act;
}

}  // namespace rprime::core
