// Internal helpers shared by agent.cpp and interpolating_agent.cpp (not
// installed). Integer-only, no division helper on any target.
#pragma once

#include <cstdint>
#include <limits>

#include "rprime/core/agent.hpp"
#include "rprime/core/fixed.hpp"

namespace rprime::core::detail {

// Fills the update fields of a step record: the previous (s, a) was updated
// with reward r (weighted rp, by phi_used). Inlined: the step's stores stay direct.
[[gnu::always_inline]] inline void record_update(step_record& rec, std::uint16_t prev_state, action prev_action, q16 r,
                                                 q16 rp, q16 phi_used, bool rho_updated) {
  rec.updated = true;
  rec.prev_state = prev_state;
  rec.prev_action = prev_action;
  rec.reward = r;
  rec.weighted_reward = rp;
  rec.phi_used = phi_used;
  rec.rho_updated = rho_updated;
}

// Clears the update fields of a step record: nothing was updated this step.
[[gnu::always_inline]] inline void record_no_update(step_record& rec) {
  rec.updated = false;
  rec.prev_state = 0;
  rec.prev_action = action::forward;
  rec.reward = q16{};
  rec.weighted_reward = q16{};
  rec.phi_used = q16{};
  rec.rho_updated = false;
}

// An action's table column, 0..3.
constexpr std::uint8_t index_of(action a) { return static_cast<std::uint8_t>(a); }

// For a 4-bit mask of tied actions: (number of set bits) << 4 | lowest set
// bit (0 for the empty mask, which never occurs).
inline constexpr std::uint8_t tie_info[16] = {0x00, 0x10, 0x11, 0x20, 0x12, 0x20, 0x21, 0x30,
                                              0x13, 0x20, 0x21, 0x30, 0x22, 0x30, 0x31, 0x40};

// (u * n) >> 32 for n <= 4 in 32-bit arithmetic: u = uh * 2^16 + ul gives
// floor(u n / 2^32) = floor((uh n + floor(ul n / 2^16)) / 2^16) (checked
// against the 64-bit product for every u and n).
constexpr std::uint32_t scale_draw(std::uint32_t u, std::uint32_t n) {
  return ((u >> 16) * n + (((u & 0xFFFFu) * n) >> 16)) >> 16;
}

// The actions whose value in `row` equals the row maximum `best` (bit a for
// action a). pre: best is the maximum of the four, so the mask is never empty.
[[gnu::always_inline]] inline unsigned tied_mask(const q16* row, q16 best) {
  return (row[0] == best ? 1u : 0u) | (row[1] == best ? 2u : 0u) | (row[2] == best ? 4u : 0u) |
         (row[3] == best ? 8u : 0u);
}

// The greedy action among the tied ones: the only one, or for n > 1 ties
// the k-th from the lowest (k from 0), k = scale_draw(u_tie, n).
[[gnu::always_inline]] inline unsigned greedy_of(unsigned tied, std::uint32_t u_tie) {
  unsigned greedy = tie_info[tied] & 0xFu;
  const unsigned n = tie_info[tied] >> 4;
  if (n > 1) {  // scale_draw(u_tie, 1) is 0: the first is the only choice
    std::uint32_t k = scale_draw(u_tie, n);
    unsigned rest = tied;
    for (; k > 0; --k) rest &= rest - 1u;  // drops the lowest tied action
    greedy = tie_info[rest] & 0xFu;
  }
  return greedy;
}

// ε-greedy: a learn step explores iff u_explore < ε·2^32, i.e.
// floor(u_explore / 4) < ε.raw (ε.raw is an integer in [0, 2^30]).
[[gnu::always_inline]] inline bool explores(step_kind kind, std::uint32_t u_explore, q30 epsilon) {
  return kind == step_kind::learn && (u_explore >> 2) < static_cast<std::uint32_t>(epsilon.raw);
}

// The action taken: the teacher's on a teach step, u_action's top two bits
// when exploring, else the greedy one.
[[gnu::always_inline]] inline action chosen(step_kind kind, bool explore, action teacher, unsigned greedy,
                                            std::uint32_t u_action) {
  if (kind == step_kind::teach) return teacher;
  if (explore) return static_cast<action>(u_action >> 30);
  return static_cast<action>(greedy);
}

// Fills the choice fields of a step record (`tied` as from tied_mask).
[[gnu::always_inline]] inline void record_choice(step_record& rec, step_kind kind, std::uint16_t state, q16 phi,
                                                 bool bump, action act, bool explore, unsigned tied, q16 rho) {
  rec.kind = kind;
  rec.state = state;
  rec.phi = phi;
  rec.bump = bump;
  rec.act = act;
  rec.explored = explore;
  rec.greedy = ((tied >> index_of(act)) & 1u) != 0;
  rec.rho = rho;
}

// ρ stays within the q16 range in Q32 (see agent.cpp).
inline constexpr std::int64_t rho_max_raw = std::int64_t{std::numeric_limits<std::int32_t>::max()} << 16;
inline constexpr std::int64_t rho_min_raw = std::int64_t{std::numeric_limits<std::int32_t>::min()} << 16;

// ρ rounded to q16, i.e. rho.to_q32<16>() without its saturation branch:
// ρ stays in [rho_min_raw, rho_max_raw] (the step clamps it there; images
// outside it do not load), so (raw + 2^15) >> 16 is in [-2^31, 2^31 - 1].
constexpr q16 rho_q16(acc32 rho) {
  return q16::from_raw(static_cast<std::int32_t>(detail::shift_round(rho.raw, 16)));
}

// ρ + inc (both Q32), clamped to [rho_min_raw, rho_max_raw] (counted).
// Inlined: the crisp step's ρ update stays in registers.
[[gnu::always_inline]] constexpr acc32 rho_add(acc32 rho, acc32 inc, saturation_counter& sat) {
  std::int64_t next = rho.raw + inc.raw;
  if (next > rho_max_raw) {
    sat.hit();
    next = rho_max_raw;
  } else if (next < rho_min_raw) {
    sat.hit();
    next = rho_min_raw;
  }
  return acc32{next};
}

// floor(n / d) for d > 0, by shift-subtract on 32-bit Arm (no
// __aeabi_uldivmod), natively elsewhere.
constexpr std::uint64_t udiv64(std::uint64_t n, std::uint64_t d) {
#if defined(__arm__)
  // Constant shifts only (armv6-m would call __aeabi_llsl/llsr for variable ones).
  std::uint64_t q = 0;
  std::uint64_t r = 0;
  for (int i = 0; i < 64; ++i) {
    r = (r << 1) | (n >> 63);
    n <<= 1;
    q <<= 1;
    if (r >= d) {
      r -= d;
      q |= 1u;
    }
  }
  return q;
#else
  return n / d;
#endif
}

// rate / (1 + t/τ) = floor(rate·τ / (τ + t)) for τ > 0. pre: 0 <= rate.raw <= 2^30.
[[gnu::noinline]] constexpr q30 annealed_by(q30 rate, std::uint32_t tau, std::uint32_t t) {
  const std::uint64_t num = static_cast<std::uint64_t>(rate.raw) * tau;  // < 2^62
  const std::uint64_t den = std::uint64_t{tau} + t;
  return q30::from_raw(static_cast<std::int32_t>(udiv64(num, den)));
}
// The annealed rate: `rate` itself when τ = 0 (one test inline), else
// annealed_by(). pre: 0 <= rate.raw <= 2^30.
[[gnu::always_inline]] constexpr q30 annealed(q30 rate, std::uint32_t tau, std::uint32_t t) {
  return tau == 0 ? rate : annealed_by(rate, tau, t);
}

// φ^k for φ in [0, 1] (q16) and k >= 1, by mul_unit (32-bit multiplies);
// never saturates (every power stays in [0, 1]). Out of line: only φ^k
// with k > 1 calls it.
[[gnu::noinline]] constexpr q16 phi_pow(q16 phi, std::uint8_t k, saturation_counter& sat) {
  q16 p = phi;
  for (std::uint8_t i = 1; i < k; ++i) p = mul_unit(p, phi, sat);
  return p;
}

}  // namespace rprime::core::detail
