// agent::step_as<T> and the helpers of its inlined step (not installed):
// included by agent.cpp, agent_counters.cpp and agent_none.cpp, each of
// which instantiates one telemetry mode. Integer-only, no division.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "agent_math.hpp"
#include "agent_update.hpp"
#include "learning_rules.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fixed.hpp"

namespace rprime::core {

// Internal linkage on purpose: each including unit compiles its own copy,
// and GCC -Os inlines a static helper that unit calls once.
namespace {  // NOLINT(cert-dcl59-cpp): private header of three agent units (see above)
using detail::index_of;
using detail::rho_q16;
using detail::rule_of;

// The largest of a table row's four values.
[[gnu::always_inline]] constexpr q16 row_max(const q16* row) { return max(max(row[0], row[1]), max(row[2], row[3])); }

// The crisp step's view of the table for the rules (learning_rules.hpp):
// s and s' are single states of weight 1, so V(s, a) is the cell itself
// and add() is one saturated add. It also tracks whether the step knows
// row s' 's maximum after the update (the choice then skips row_max).
class crisp_view {
 public:
  [[gnu::always_inline]] crisp_view(q16* prev_row, q16& cell, const q16* next_row, bool same_state)
      : prev_row_(prev_row), cell_(&cell), next_max_(row_max(next_row)), same_(same_state) {}

  [[nodiscard]] q16 value() const { return *cell_; }
  [[nodiscard]] q16 next_max() const { return next_max_; }
  // R(s,a) += d (weight 1: round(d·1) = d), clamped and counted. Row s' is
  // unchanged unless s' = s.
  [[gnu::always_inline]] void add(q32_sum<16> d, saturation_counter& sat) {
    *cell_ = (q32_sum<16>{*cell_} + d).saturate(sat);
    best_ = next_max_;
    have_best_ = !same_;
  }
  // After add(): a is greedy in s. Row s' 's maximum is then known: it is
  // row s 's if s' = s, else unchanged.
  [[gnu::always_inline]] bool greedy_after() {
    max_after_ = row_max(prev_row_);
    best_ = same_ ? max_after_ : next_max_;
    have_best_ = true;
    return *cell_ == max_after_;
  }
  [[nodiscard]] q16 max_after() const { return max_after_; }
  [[nodiscard]] q16 next_max_after() const { return best_; }

  // Row s' 's maximum after the update, when have_best().
  [[nodiscard]] bool have_best() const { return have_best_; }
  [[nodiscard]] q16 best() const { return best_; }

 private:
  const q16* prev_row_;
  q16* cell_;
  q16 next_max_;
  q16 max_after_{};
  q16 best_{};
  bool same_;
  bool have_best_ = false;
};

}  // namespace

template <telemetry T>
action agent::step_as(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher) {
  constexpr bool record = T == telemetry::full;   // last_ is written
  constexpr bool count = T != telemetry::none;    // every counter (updates always)
  if (state >= state_count_) panic("rprime::core::agent: encoded state out of range for this table");
  if constexpr (count) {
    ++counters_.steps;
    if (bump) ++counters_.bumps;
  }
  q16* const next_row = table_ + std::size_t{state} * action_count;

  // 1-2. Reward and update of the previous (s, a) on one cell.
  bool have_best = false;  // best (below) is known: the update read row s' already
  q16 best{};
  if (has_prev_ && kind != step_kind::eval) {
    // update_previous() written out: this step reads the view after the
    // update (row s' 's maximum), and every form of update_previous() that
    // hands the view back costs Cortex-M0 instructions (docs/PERFORMANCE.md).
    const q16 r = reward_of_previous(bump);
    const unsigned rule = rule_;
    q16 phi_used;
    const q16 rp = weighted(rule, r, phi, phi_used);
    q16* const prev_row = table_ + std::size_t{prev_state_} * action_count;
    crisp_view view(prev_row, prev_row[index_of(prev_action_)], next_row, state == prev_state_);
    apply_update<count, record>(view, rule, r, rp, phi_used);
    have_best = view.have_best();
    best = view.best();
  } else if constexpr (record) {
    detail::record_no_update(last_);
  }

  // 3. Choice in s', with the step's three draws whatever happens.
  const step_draws u = draw();
  if (!have_best) best = row_max(next_row);
  const unsigned tied = detail::tied_mask(next_row, best);
  const unsigned greedy = detail::greedy_of(tied, u.tie);
  const bool explore = detail::explores(kind, u.explore, config_.epsilon);
  const action act = detail::chosen(kind, explore, teacher, greedy, u.act);
  if constexpr (count) {
    // explore implies a learn step; spelled out, GCC -Os folds this test
    // into chosen()'s (docs/PERFORMANCE.md, "Budgets").
    if (explore && kind != step_kind::teach) ++counters_.explorations;
  }
  if constexpr (record) detail::record_choice(last_, kind, state, phi, bump, act, explore, tied, rho16_);
  remember(state, phi, act);
  return act;
}

}  // namespace rprime::core
