#include "rprime/core/interpolating_agent.hpp"

#include "agent_math.hpp"
#include "agent_update.hpp"
#include "learning_rules.hpp"

namespace rprime::core {

namespace {

using detail::index_of;

// V(s, a) = sum_j w_j Q(s_j, a), rounded to q16 (a weighted mean of q16
// values: it fits, the clamp only guards rounding at the extremes).
q16 interp(const q16* table, const fuzzy_neighbour* n, std::uint8_t count, std::uint8_t a, saturation_counter& sat) {
  weighted_sum<16> sum;
  for (std::uint8_t j = 0; j < count; ++j) sum.add(table[std::size_t{n[j].state} * action_count + a], n[j].weight);
  return sum.round(sat);
}

// V(s, ·) for the four actions; returns the maximum.
q16 interp_row(const q16* table, const fuzzy_neighbour* n, std::uint8_t count, q16 v[action_count],
               saturation_counter& sat) {
  weighted_sum<16> sum[action_count]{};
  for (std::uint8_t j = 0; j < count; ++j) {
    const q16* row = table + std::size_t{n[j].state} * action_count;
    // cppcheck-suppress constStatement ; false positive: sum[a] accumulates
    for (std::uint8_t a = 0; a < action_count; ++a) sum[a].add(row[a], n[j].weight);
  }
  q16 best{};
  for (std::uint8_t a = 0; a < action_count; ++a) {
    v[a] = sum[a].round(sat);
    if (a == 0 || v[a] > best) best = v[a];
  }
  return best;
}

// The interpolated step's view of the table for the rules
// (learning_rules.hpp): s = prev[0, prev_count), s' = next[0, next_count),
// V(x, b) = sum_j w_j Q(x_j, b) rounded to q16. With one neighbour of
// weight 1 every value is the cell itself and add() is the crisp add, so
// a crisp state steps bit-identically to the crisp step.
class fuzzy_view {
 public:
  fuzzy_view(q16* table, const fuzzy_neighbour* prev, std::uint8_t prev_count, const fuzzy_neighbour* next,
             std::uint8_t next_count, std::uint8_t a, saturation_counter& sat)
      : table_(table),
        prev_(prev),
        next_(next),
        prev_count_(prev_count),
        next_count_(next_count),
        a_(a),
        sat_(&sat),
        value_(interp(table, prev, prev_count, a, sat)),
        next_max_(row_max(table, next, next_count, sat)) {}

  [[nodiscard]] q16 value() const { return value_; }
  [[nodiscard]] q16 next_max() const { return next_max_; }
  // Q(s_i, a) += round(d·w_i) for every state of s, clamped and counted.
  void add(q32_sum<16> d, saturation_counter& sat) {
    for (std::uint8_t i = 0; i < prev_count_; ++i) {
      q16& cell = table_[std::size_t{prev_[i].state} * action_count + a_];
      cell = (q32_sum<16>{cell} + mul(d, prev_[i].weight)).saturate(sat);
    }
  }
  // After add(): V(s, a) == max_b V(s, b).
  bool greedy_after() {
    q16 vs[action_count];
    max_after_ = interp_row(table_, prev_, prev_count_, vs, *sat_);
    return vs[a_] == max_after_;
  }
  [[nodiscard]] q16 max_after() const { return max_after_; }
  [[nodiscard]] q16 next_max_after() const { return row_max(table_, next_, next_count_, *sat_); }

 private:
  // max_b V(x, b) of the fuzzy state n[0, count).
  static q16 row_max(const q16* table, const fuzzy_neighbour* n, std::uint8_t count, saturation_counter& sat) {
    q16 v[action_count];
    return interp_row(table, n, count, v, sat);
  }

  q16* table_;
  const fuzzy_neighbour* prev_;
  const fuzzy_neighbour* next_;
  std::uint8_t prev_count_;
  std::uint8_t next_count_;
  std::uint8_t a_;
  saturation_counter* sat_;
  q16 value_{};
  q16 next_max_{};
  q16 max_after_{};
};

}  // namespace

action agent::step_fuzzy(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher,
                         const fuzzy_neighbour* next, std::uint8_t next_count, const fuzzy_neighbour* prev,
                         std::uint8_t prev_count) {
  constexpr std::uint8_t max_count = 128;
  if (state >= state_count_) panic("rprime::core::agent: encoded state out of range for this table");
  if (index_of(teacher) >= action_count) panic("rprime::core::agent::teach: not an action");
  if (next_count < 1 || next_count > max_count) panic("rprime::core::agent: fuzzy state size out of range");
  std::int32_t wsum = 0;
  for (std::uint8_t j = 0; j < next_count; ++j) {
    if (next[j].state >= state_count_) panic("rprime::core::agent: fuzzy neighbour out of range for this table");
    wsum += next[j].weight.raw;
  }
  if (wsum != q16::one_raw) panic("rprime::core::agent: fuzzy state weights do not sum to one");
  ++counters_.steps;
  if (bump) ++counters_.bumps;

  update_previous<true, true>(kind, bump, phi, [&] {
    if (prev_count < 1 || prev_count > max_count) panic("rprime::core::agent: previous fuzzy state size out of range");
    return fuzzy_view(table_, prev, prev_count, next, next_count, index_of(prev_action_), sat_);
  });

  // Choice in s' on the interpolated values (after the update), with the
  // crisp step's draws and tie rule.
  const step_draws u = draw();
  q16 v[action_count];
  const q16 best = interp_row(table_, next, next_count, v, sat_);
  const unsigned tied = detail::tied_mask(v, best);
  const bool explore = detail::explores(kind, u.explore, config_.epsilon);
  const action act = detail::chosen(kind, explore, teacher, detail::greedy_of(tied, u.tie), u.act);
  if (explore) ++counters_.explorations;
  detail::record_choice(last_, kind, state, phi, bump, act, explore, tied, rho16_);
  remember(state, phi, act);
  return act;
}

}  // namespace rprime::core
