// agent::step_as<T> and the helpers of its inlined step (not installed):
// included by agent.cpp, agent_counters.cpp and agent_none.cpp, each of
// which instantiates one telemetry mode. Integer-only, no division.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "agent_math.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fixed.hpp"

namespace rprime::core {

// Internal linkage on purpose: each including unit compiles its own copy,
// and GCC -Os inlines a static helper that unit calls once.
namespace {  // NOLINT(cert-dcl59-cpp): private header of three agent units (see above)
using detail::index_of;
using detail::rho_q16;

// The largest of a table row's four values.
[[gnu::always_inline]] constexpr q16 row_max(const q16* row) {
  // On raw values: the defaulted <=> is an out-of-line call at -Os.
  const std::int32_t a = row[0].raw > row[1].raw ? row[0].raw : row[1].raw;
  const std::int32_t b = row[2].raw > row[3].raw ? row[2].raw : row[3].raw;
  return q16::from_raw(a > b ? a : b);
}

// mul(r, phi, sat) for a validated reward (|r| <= 1000) and 0 <= φ <= 1,
// in 32-bit arithmetic; other φ (an encoded_state built by hand) take mul().
// With r = h * 2^16 + l, 0 <= l < 2^16, |h| <= 1000:
// (r φ + 2^15) >> 16 = h φ + ((l φ + 2^15) >> 16) exactly, |h φ| <= 2^26,
// l φ + 2^15 < 2^32, and |r φ| <= |r| never saturates.
[[gnu::always_inline]] constexpr q16 weight_reward(q16 r, q16 phi, saturation_counter& sat) {
  const auto p = static_cast<std::uint32_t>(phi.raw);
  if (p > static_cast<std::uint32_t>(q16::one_raw)) return mul(r, phi, sat);
  const std::int32_t h = r.raw >> 16;
  const std::uint32_t l = static_cast<std::uint32_t>(r.raw) & 0xFFFFu;
  return q16::from_raw(h * static_cast<std::int32_t>(p) + static_cast<std::int32_t>((l * p + (1u << 15)) >> 16));
}

// x * y exactly, for 0 <= y < 2^31. armv6-m has no 32x32 -> 64 multiply
// (libgcc's __aeabi_lmul does 64x64): there, with x = xh 2^16 + xl and
// y = yh 2^16 + yl (xh = x >> 16 in [-2^15, 2^15), 0 <= xl, yl < 2^16,
// 0 <= yh < 2^15), x y = xh yh 2^32 + (xh yl + xl yh) 2^16 + xl yl, and
// each of the four partial products fits 32 bits (|xh yh| < 2^30,
// |xh yl| < 2^31, xl yh < 2^31, xl yl < 2^32).
[[gnu::always_inline]] constexpr std::int64_t mul_wide(std::int32_t x, q30 y) {
  const auto u = static_cast<std::uint32_t>(y.raw);
#if defined(__ARM_ARCH_6M__)
  const std::int32_t xh = x >> 16;
  const std::uint32_t xl = static_cast<std::uint32_t>(x) & 0xFFFFu;
  const auto yh = static_cast<std::int32_t>(u >> 16);
  const std::uint32_t yl = u & 0xFFFFu;
  const std::int64_t mid = std::int64_t{xh * static_cast<std::int32_t>(yl)} + static_cast<std::int32_t>(xl) * yh;
  return std::int64_t{xh * yh} * (std::int64_t{1} << 32) + mid * (std::int64_t{1} << 16) + std::int64_t{xl * yl};
#else
  return std::int64_t{x} * u;
#endif
}

// delta * y for an int64 delta and a q30 y in [0, 1]: mul_wide when delta
// fits 32 bits (always, except for extreme table values), else 64x64.
constexpr std::int64_t wide_mul_q30(std::int64_t delta, q30 y) {
  if (delta >= std::numeric_limits<std::int32_t>::min() && delta <= std::numeric_limits<std::int32_t>::max()) {
    return mul_wide(static_cast<std::int32_t>(delta), y);
  }
  return delta * y.raw;
}

// R/R': cell += round(α·delta) with delta = rp − rho16 + next_max − cell
// (int64: up to 2^33 in magnitude), saturated to int32 (counted). The usual
// case, delta and the sum within int32, is all 32-bit.
[[gnu::always_inline]] inline std::int32_t r_update(std::int32_t cell, std::int32_t rp, std::int32_t rho16,
                                                     std::int32_t next_max, q30 alpha, saturation_counter& sat) {
  std::int32_t d = 0;
  std::int32_t out = 0;
  if (!__builtin_sub_overflow(rp, rho16, &d) && !__builtin_add_overflow(d, next_max, &d) &&
      !__builtin_sub_overflow(d, cell, &d) && !__builtin_add_overflow(cell, detail::round_mul_q30(d, alpha.raw), &out)) {
    return out;
  }
  const std::int64_t delta = std::int64_t{rp} - rho16 + next_max - cell;
  return detail::saturate_i32(cell + detail::shift_round(wide_mul_q30(delta, alpha), 30), sat);
}

// Q/Q': Q(s,a) += α (r' + γ max Q(s') − Q(s,a)); |delta| < 2^33, so
// delta·α < 2^63. Out of line: keeps the R/R' step's registers free.
[[gnu::noinline]] void q_update(q16& cell, q16 rp, q16 next_max, const agent_config& c, saturation_counter& sat) {
  const std::int64_t discounted = detail::shift_round(std::int64_t{next_max.raw} * c.gamma.raw, 30);
  const std::int64_t delta = std::int64_t{rp.raw} + discounted - cell.raw;
  cell = q16{detail::saturate_i32(cell.raw + detail::shift_round(delta * c.alpha.raw, 30), sat)};
}

// DiffQ/DiffQ': δ = r' − ρ + max Q(s') − Q(s,a); Q(s,a) += α δ;
// ρ += η α δ (rate annealed as configured, t = `updates`).
[[gnu::noinline]] void diffq_update(q16& cell, q16 rp, q16 next_max, acc32& rho, std::uint32_t updates,
                                    const agent_config& c, saturation_counter& sat) {
  const std::int64_t delta = std::int64_t{rp.raw} - rho_q16(rho).raw + next_max.raw - cell.raw;
  cell = q16{detail::saturate_i32(cell.raw + detail::shift_round(delta * c.alpha.raw, 30), sat)};
  const q30 rate = detail::annealed(detail::eta_alpha(c), c.beta_anneal, updates);
  rho = detail::rho_add(rho, detail::rho_step(delta, rate, sat), sat);
}

// agent::rule_: what the step does for a configuration, decided once in
// configure() instead of on every step.
constexpr std::uint8_t rule_weighted = 1;    // R'/Q'/DiffQ': r' = φ^k r
constexpr std::uint8_t rule_phi_acted = 2;   // φ of s (phi_source::acted)
constexpr std::uint8_t rule_phi_power = 4;   // k > 1
constexpr std::uint8_t rule_q = 8;           // Q/Q'
constexpr std::uint8_t rule_diffq = 16;      // DiffQ/DiffQ'
constexpr std::uint8_t rule_annealed = 32;   // R/R': β / (1 + t/τ)
constexpr std::uint8_t rule_of(const agent_config& c) {
  unsigned r = 0;
  if (is_weighted(c.algo)) r |= rule_weighted;
  if (c.phi == phi_source::acted) r |= rule_phi_acted;
  if (c.phi_power > 1) r |= rule_phi_power;
  if (is_q_learning(c.algo)) r |= rule_q;
  if (is_differential(c.algo)) r |= rule_diffq;
  if (c.beta_anneal != 0) r |= rule_annealed;
  return static_cast<std::uint8_t>(r);
}
static_assert(rule_of(agent_config{}) == rule_weighted, "agent::rule_'s initial value is the default configuration's");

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
  step_record& rec = last_;  // every field is stored once below (no zero-fill)

  // 1-2. Reward and update of the previous (s, a).
  bool have_best = false;  // best (below) is known: the update read row s' already
  q16 best{};
  if (has_prev_ && kind != step_kind::eval) {
    const q16 r = bump ? config_.rewards.bump : reward_of_[index_of(prev_action_)];
    q16 phi_used = q16::one();
    q16 rp = r;
    const unsigned rule = rule_;
    if ((rule & rule_weighted) != 0) {
      phi_used = phi;
      if ((rule & (rule_phi_acted | rule_phi_power)) != 0) {  // one test for the paper's φ'
        if ((rule & rule_phi_acted) != 0) phi_used = prev_phi_;
        if ((rule & rule_phi_power) != 0) phi_used = detail::phi_pow(phi_used, config_.phi_power);
      }
      rp = weight_reward(r, phi_used, sat_);
    }
    q16* const prev_row = table_ + std::size_t{prev_state_} * action_count;
    q16& cell = prev_row[index_of(prev_action_)];
    const q16 next_max = row_max(next_row);
    bool rho_updated = false;

    if ((rule & (rule_q | rule_diffq)) == 0) {  // R/R': one test
      // R(s,a) += α (r' − ρ + max R(s') − R(s,a)).
      const q16 rho16 = rho16_;
      cell = q16{r_update(cell.raw, rp.raw, rho16.raw, next_max.raw, config_.alpha, sat_)};
      // Greedy test after the update (Fig. 2): a is greedy iff R(s,a) = max_b R(s,b).
      const q16 cur_max = row_max(prev_row);
      // The maximum of row s' after the update, for the choice below.
      best = state == prev_state_ ? cur_max : next_max;
      have_best = true;
      if (cell == cur_max) {
        // ρ += β (r' − ρ + max R(s') − max R(s)), both maxima read after the
        // R update as in Fig. 2: max R(s') changed only if s' = s, and then
        // it is cur_max (= best). Q16 term × Q30 β -> Q32.
        // term = r' − ρ + max R(s') − max R(s), clamped to int32 (counted);
        // 32-bit unless an intermediate sum overflows.
        std::int32_t bounded = 0;
        if (__builtin_sub_overflow(rp.raw, rho16.raw, &bounded) || __builtin_add_overflow(bounded, best.raw, &bounded) ||
            __builtin_sub_overflow(bounded, cur_max.raw, &bounded)) {
          bounded = detail::saturate_i32(std::int64_t{rp.raw} - rho16.raw + best.raw - cur_max.raw, sat_);
        }
        const q30 beta =
            (rule & rule_annealed) == 0 ? config_.beta
                                        : detail::annealed(config_.beta, config_.beta_anneal, counters_.updates);
        set_rho(detail::rho_add(rho_, detail::round_mul_q30_q32(bounded, beta.raw), sat_));
        rho_updated = true;
        if constexpr (count) ++counters_.rho_updates;
      }
    } else if ((rule & rule_q) != 0) {
      q_update(cell, rp, next_max, config_, sat_);
      // Row s' is unchanged unless s' = s.
      if (state != prev_state_) {
        best = next_max;
        have_best = true;
      }
    } else {  // DiffQ/DiffQ'
      diffq_update(cell, rp, next_max, rho_, counters_.updates, config_, sat_);
      set_rho(rho_);
      if (state != prev_state_) {
        best = next_max;
        have_best = true;
      }
      rho_updated = true;
      if constexpr (count) ++counters_.rho_updates;
    }
    ++counters_.updates;
    if constexpr (record) detail::record_update(rec, prev_state_, prev_action_, r, rp, phi_used, rho_updated);
  } else if constexpr (record) {
    detail::record_no_update(rec);
  }

  // 3. Choice in s': exactly one draw per stream per step, whatever happens.
  const std::uint32_t u_explore = explore_rng_.next();
  const std::uint32_t u_action = action_rng_.next();
  const std::uint32_t u_tie = tie_rng_.next();
  if (!have_best) best = row_max(next_row);
  const unsigned tied = detail::tied_mask(next_row[0].raw, next_row[1].raw, next_row[2].raw, next_row[3].raw, best.raw);
  const unsigned greedy = detail::greedy_of(tied, u_tie);
  const bool explore = detail::explores(kind, u_explore, config_.epsilon);
  const action act = detail::chosen(kind, explore, teacher, greedy, u_action);
  if constexpr (count) {
    // explore implies a learn step; spelled out, GCC -Os folds this test into
    // chosen()'s (M0: 498 instructions per step, 500 without).
    if (explore && kind != step_kind::teach) ++counters_.explorations;
  }
  if constexpr (record) detail::record_choice(rec, kind, state, phi, bump, act, explore, tied, rho16_);

  prev_state_ = state;
  prev_action_ = act;
  prev_phi_ = phi;
  has_prev_ = true;
  return act;
}

}  // namespace rprime::core
