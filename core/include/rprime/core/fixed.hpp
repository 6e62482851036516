// Fixed-point numbers with the Q format in the type.
//
//   q32<F>  : std::int32_t raw, Q(31-F).F, value = raw / 2^F.
//   q16     : q32<16>, Q15.16, range [-32768, 32768 - 2^-16]. Table values,
//             rewards, φ, membership degrees.
//   q30     : q32<30>, Q1.30, range [-2, 2). Coefficients α, β, ε, γ.
//   q64<F>  : std::int64_t raw, Q(63-F).F. acc32 = q64<32> is the ρ
//             accumulator: an increment of 2^-32 survives, so β = 1e-5
//             still moves ρ.
//
// Overflow: every operation follows one of three policies (after CNL's
// overflow tags and libfixmath's fix16_sadd/fix16_smul), and its signature
// says which: a saturation_counter& parameter is the saturating policy.
//   saturating  clamps to the range and counts the clamp in the
//               saturation_counter the caller passes: add, sub, mul,
//               mul_unit's general case, from_int(v, sat),
//               from_ratio(num, den, sat), q32_sum::saturate,
//               weighted_sum::round, q64::to_q32;
//   exact       cannot overflow within its documented range, so it takes
//               no counter: q32_sum's + and -, mul(q32_sum, q30),
//               mul(q32_sum, q16), weighted_sum::add, mul_acc;
//   trapping    a value that does not fit is a broken precondition: a
//               compile error in a constant expression (q_lit, default
//               member initialisers), rprime::core::panic() at run time:
//               from_int(v), from_ratio(num, den).
// So overflow is never silent.
// Rounding, one rule everywhere: to nearest, ties toward +infinity
// (add half, then floor; >> on negative values is arithmetic from C++20):
// every multiply, from_ratio, from_double, round_to_int, weighted_sum and
// q64 -> q32.
// Multiplies, all here, with their armv6-m forms (no 32x32 -> 64 multiply
// there, so a 64-bit product is a libgcc call): mul (general, 64-bit),
// mul_unit (a q16 times a q16 in [0, 1]: 32-bit), mul(q32_sum, q30) (a
// step's δ times α: detail::round_mul_q30_split), mul_acc (a q16 times a
// q30 rate into Q32: detail::round_mul_q30_q32_split), mul(q32_sum, q16)
// and weighted_sum (interpolation weights, 64-bit: hosts and the
// interpolated step only).
// Comparisons are inline raw-value compares, and max() a raw select, so
// code on q32 values costs what code on their raw integers costs.
// Everything here is constexpr; from_double()/to_double() exist for
// configuration and printing on hosts and must not be used by core .cpp
// files (the Cortex-M0 nm check rejects soft-float helpers).
#pragma once

#include <compare>
#include <cstdint>
#include <limits>

#include "rprime/core/status.hpp"

namespace rprime::core {

// Counts saturation events. Sticky at UINT32_MAX.
struct saturation_counter {
  std::uint32_t count = 0;  // saturations so far
  // Counts one saturation.
  constexpr void hit() {
    if (count != std::numeric_limits<std::uint32_t>::max()) ++count;
  }
};

namespace detail {
// Clamps v to int32, counting a clamp in `sat`.
[[gnu::always_inline]] constexpr std::int32_t saturate_i32(std::int64_t v, saturation_counter& sat) {
  if (v > std::numeric_limits<std::int32_t>::max()) {
    sat.hit();
    return std::numeric_limits<std::int32_t>::max();
  }
  if (v < std::numeric_limits<std::int32_t>::min()) {
    sat.hit();
    return std::numeric_limits<std::int32_t>::min();
  }
  return static_cast<std::int32_t>(v);
}
// v itself when it fits int32; else a broken precondition: not a constant
// expression (a compile error where constant-evaluated), panic() at run time.
constexpr std::int32_t trap_i32(std::int64_t v) {
  if (v > std::numeric_limits<std::int32_t>::max() || v < std::numeric_limits<std::int32_t>::min()) {
    panic("rprime::core::q32: value out of range");
  }
  return static_cast<std::int32_t>(v);
}
// n/d rounded to nearest, ties toward +infinity: floor((2n + d) / 2d).
// pre: d != 0, |n| < 2^62.
constexpr std::int64_t ratio_round(std::int64_t n, std::int64_t d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  const std::int64_t num = 2 * n + d;
  const std::int64_t den = 2 * d;
  const std::int64_t q = num / den;  // toward zero
  return (num % den != 0 && num < 0) ? q - 1 : q;
}
// v / 2^shift rounded to nearest, ties toward +infinity. pre: 0 <= shift < 63.
[[gnu::always_inline]] constexpr std::int64_t shift_round(std::int64_t v, int shift) {
  if (shift == 0) return v;
  return (v + (std::int64_t{1} << (shift - 1))) >> shift;
}
// round(d·a / 2^30) = floor((d·a + 2^29) / 2^30) for 0 <= a <= 2^30, in
// 32-bit operations only (for cores without a 32x32 -> 64 multiply, e.g.
// armv6-m). The result fits int32: |d·a| / 2^30 <= |d| < 2^31. With
// d = dh 2^16 + dl and a = ah 2^16 + al (dh = d >> 16 in [-2^15, 2^15),
// 0 <= dl, al < 2^16, 0 <= ah <= 2^14), d·a = 4 dh ah 2^30 +
// (dh al + dl ah) 2^16 + dl al. Splitting dh al = q1 2^14 + r1,
// dl ah = q2 2^14 + r2 (0 <= r1, r2 < 2^14) and dl al = q3 2^30 + r3
// (0 <= r3 < 2^30):
//   result = 4 dh ah + q1 + q2 + q3 + floor(((r1 + r2) 2^16 + r3 + 2^29) / 2^30),
// where (r1 + r2) 2^16 + r3 + 2^29 < 2^31 + 2^30 + 2^29 < 2^32. The sum is
// taken modulo 2^32, exact because the result fits int32 (tests compare it
// with the 64-bit expression).
[[gnu::always_inline]] constexpr std::int32_t round_mul_q30_split(std::int32_t d, std::int32_t a) {
  const auto u = static_cast<std::uint32_t>(a);
  const std::int32_t dh = d >> 16;
  const std::uint32_t dl = static_cast<std::uint32_t>(d) & 0xFFFFu;
  const std::uint32_t ah = u >> 16;
  const std::uint32_t al = u & 0xFFFFu;
  const std::int32_t m1 = dh * static_cast<std::int32_t>(al);  // |m1| < 2^31
  const std::uint32_t m2 = dl * ah;                             // < 2^30
  const std::uint32_t m3 = dl * al;                             // < 2^32
  const std::uint32_t tail =
      (((static_cast<std::uint32_t>(m1) & 0x3FFFu) + (m2 & 0x3FFFu)) << 16) + (m3 & 0x3FFFFFFFu) + (1u << 29);
  const std::uint32_t sum = static_cast<std::uint32_t>(4 * dh * static_cast<std::int32_t>(ah)) +
                            static_cast<std::uint32_t>(m1 >> 14) + (m2 >> 14) + (m3 >> 30) + (tail >> 30);
  return static_cast<std::int32_t>(sum);
}
// round(d·a / 2^30) as above: the 32-bit split on armv6-m, one 64-bit
// multiply elsewhere. pre: 0 <= a <= 2^30.
[[gnu::always_inline]] constexpr std::int32_t round_mul_q30(std::int32_t d, std::int32_t a) {
#if defined(__ARM_ARCH_6M__)
  return round_mul_q30_split(d, a);
#else
  return static_cast<std::int32_t>((std::int64_t{d} * a + (std::int64_t{1} << 29)) >> 30);
#endif
}
// round(d·a / 2^14) = floor((d·a + 2^13) / 2^14) for 0 <= a <= 2^30 (a
// q16 times a q30 rounded to Q32, the ρ increment), in 32-bit multiplies
// only. With d = dh 2^16 + dl and a = ah 2^16 + al as in
// round_mul_q30_split, d·a = dh ah 2^32 + (dh al + dl ah) 2^16 + dl al;
// the first two terms are multiples of 2^14, so
//   result = dh ah 2^18 + 4 (dh al + dl ah) + ((dl al + 2^13) >> 14),
// with dl al + 2^13 < 2^32, |dh al| < 2^31 and dl ah < 2^30 (their sum in
// int64).
[[gnu::always_inline]] constexpr std::int64_t round_mul_q30_q32_split(std::int32_t d, std::int32_t a) {
  const auto u = static_cast<std::uint32_t>(a);
  const std::int32_t dh = d >> 16;
  const std::uint32_t dl = static_cast<std::uint32_t>(d) & 0xFFFFu;
  const auto ah = static_cast<std::int32_t>(u >> 16);
  const std::uint32_t al = u & 0xFFFFu;
  const std::int64_t top = static_cast<std::int64_t>(dh * ah) * (std::int64_t{1} << 18);  // |dh ah| <= 2^29
  const std::int32_t m1 = dh * static_cast<std::int32_t>(al);                     // |m1| < 2^31
  const auto m2 = static_cast<std::int32_t>(dl * static_cast<std::uint32_t>(ah));  // < 2^30
  const std::int64_t mid = (static_cast<std::int64_t>(m1) + m2) * 4;
  return top + mid + ((dl * al + (1u << 13)) >> 14);
}
// round(d·a / 2^14) as above: the split on armv6-m, one 64-bit multiply
// elsewhere. pre: 0 <= a <= 2^30.
[[gnu::always_inline]] constexpr std::int64_t round_mul_q30_q32(std::int32_t d, std::int32_t a) {
#if defined(__ARM_ARCH_6M__)
  return round_mul_q30_q32_split(d, a);
#else
  return (std::int64_t{d} * a + (std::int64_t{1} << 13)) >> 14;
#endif
}
}  // namespace detail

template <int F>
// A signed Q(31-F).F fixed-point number: value = raw / 2^F (see above).
struct q32 {
  static_assert(F >= 1 && F <= 30, "q32 needs 1..30 fractional bits");
  static constexpr int frac_bits = F;  // F, the fractional bits
  static constexpr std::int32_t one_raw = std::int32_t{1} << F;  // raw value of 1.0

  std::int32_t raw = 0;  // the stored integer, value * 2^F

  // The number whose raw value is r.
  static constexpr q32 from_raw(std::int32_t r) { return q32{r}; }
  // The largest value, (2^31 - 1) / 2^F.
  static constexpr q32 max() { return q32{std::numeric_limits<std::int32_t>::max()}; }
  // The smallest value, -2^31 / 2^F.
  static constexpr q32 min() { return q32{std::numeric_limits<std::int32_t>::min()}; }
  static constexpr q32 one() { return q32{one_raw}; }  // pre: F <= 30

  // v as q32<F>; saturating: clamped and counted when it does not fit.
  static constexpr q32 from_int(std::int32_t v, saturation_counter& sat) {
    return q32{detail::saturate_i32(std::int64_t{v} * one_raw, sat)};
  }
  // v as q32<F>; trapping: pre: v fits (a compile error in a constant
  // expression, panic() at run time otherwise).
  static constexpr q32 from_int(std::int32_t v) { return q32{detail::trap_i32(std::int64_t{v} * one_raw)}; }
  // num/den rounded to nearest, ties toward +infinity; saturating (clamped
  // and counted). pre: den != 0, |num| < 2^(62-F). Integer-only: usable on
  // targets at configuration time.
  static constexpr q32 from_ratio(std::int64_t num, std::int64_t den, saturation_counter& sat) {
    return q32{detail::saturate_i32(detail::ratio_round(num * one_raw, den), sat)};
  }
  // num/den as above; trapping: pre: it fits (compile error / panic()).
  static constexpr q32 from_ratio(std::int64_t num, std::int64_t den) {
    return q32{detail::trap_i32(detail::ratio_round(num * one_raw, den))};
  }
  // Host helpers (configuration, printing). Rounded to nearest, ties
  // toward +infinity; saturated without counting (host input is checked
  // by its parser).
  static constexpr q32 from_double(double v) {
    const double scaled = v * static_cast<double>(one_raw) + 0.5;
    if (scaled >= 2147483647.0) return max();
    if (scaled < -2147483648.0) return min();
    auto r = static_cast<std::int64_t>(scaled);  // toward zero, then floor
    if (static_cast<double>(r) > scaled) --r;
    return q32{static_cast<std::int32_t>(r)};
  }
  // The value as a double (host helper).
  [[nodiscard]] constexpr double to_double() const {
    return static_cast<double>(raw) / static_cast<double>(one_raw);
  }
  // Integer part rounded to nearest (ties toward +infinity).
  [[nodiscard]] constexpr std::int32_t round_to_int() const {
    return static_cast<std::int32_t>(detail::shift_round(raw, F));
  }

  // Raw-value comparisons, inlined (the defaulted <=> is an out-of-line
  // call at -Os, so the relational operators are written out).
  // a equals b.
  [[gnu::always_inline]] friend constexpr bool operator==(q32 a, q32 b) { return a.raw == b.raw; }
  // a is less than b.
  [[gnu::always_inline]] friend constexpr bool operator<(q32 a, q32 b) { return a.raw < b.raw; }
  // a is greater than b.
  [[gnu::always_inline]] friend constexpr bool operator>(q32 a, q32 b) { return a.raw > b.raw; }
  // a is less than or equal to b.
  [[gnu::always_inline]] friend constexpr bool operator<=(q32 a, q32 b) { return a.raw <= b.raw; }
  // a is greater than or equal to b.
  [[gnu::always_inline]] friend constexpr bool operator>=(q32 a, q32 b) { return a.raw >= b.raw; }
  friend constexpr auto operator<=>(q32, q32) = default;  // raw-value ordering
};

// The larger of a and b (a select of raw values: one compare and move on
// armv6-m, where a select of the struct goes through the stack).
template <int F>
[[gnu::always_inline]] constexpr q32<F> max(q32<F> a, q32<F> b) {
  return q32<F>::from_raw(a.raw > b.raw ? a.raw : b.raw);
}

// Q15.16: table values, rewards, φ, membership degrees.
using q16 = q32<16>;
// Q1.30: the coefficients α, β, ε, γ.
using q30 = q32<30>;

// A literal, evaluated at compile time only (safe in default member
// initialisers of core types: no floating point reaches the object code).
template <int F>
consteval q32<F> q_lit(double v) {
  return q32<F>::from_double(v);
}

// a + b, saturated and counted.
template <int F>
constexpr q32<F> add(q32<F> a, q32<F> b, saturation_counter& sat) {
  return q32<F>{detail::saturate_i32(std::int64_t{a.raw} + b.raw, sat)};
}
// a - b, saturated and counted.
template <int F>
constexpr q32<F> sub(q32<F> a, q32<F> b, saturation_counter& sat) {
  return q32<F>{detail::saturate_i32(std::int64_t{a.raw} - b.raw, sat)};
}
// a * b in a's format (b may have another format, e.g. a q30
// coefficient). Round to nearest, ties toward +infinity; saturated, counted.
template <int F, int G>
constexpr q32<F> mul(q32<F> a, q32<G> b, saturation_counter& sat) {
  return q32<F>{detail::saturate_i32(detail::shift_round(std::int64_t{a.raw} * b.raw, G), sat)};
}

// a * b for a q16 b in [0, 1] (a reward times a certainty φ): mul()'s
// value, in 32-bit multiplies only; any other b takes mul(). With
// a = h 2^16 + l, 0 <= l < 2^16: (a b + 2^15) >> 16 = h b + ((l b + 2^15) >> 16)
// exactly, h b is in [-2^31, 2^31 − 2^16], l b + 2^15 < 2^32, and the
// result, |a b| <= |a|, never saturates.
[[gnu::always_inline]] constexpr q32<16> mul_unit(q32<16> a, q32<16> b, saturation_counter& sat) {
  const auto p = static_cast<std::uint32_t>(b.raw);
  if (p > static_cast<std::uint32_t>(q32<16>::one_raw)) return mul(a, b, sat);
  const std::int32_t h = a.raw >> 16;
  const std::uint32_t l = static_cast<std::uint32_t>(a.raw) & 0xFFFFu;
  return q32<16>::from_raw(h * static_cast<std::int32_t>(p) + static_cast<std::int32_t>((l * p + (1u << 15)) >> 16));
}

template <int F>
// An exact sum of q32<F> terms, |sum| < 2^63: value = (lo + hi·2^32) / 2^F.
// Each + or − is one 32-bit add and an overflow test; hi moves only when
// the running sum leaves int32, so a sum that fits costs what int32
// arithmetic costs (armv6-m has no 64-bit add or multiply). Nothing is
// rounded or clamped until saturate() narrows it back to q32<F>.
struct q32_sum {
  std::int32_t lo = 0;  // the sum modulo 2^32, as a signed value
  std::int32_t hi = 0;  // (sum − lo) / 2^32; 0 exactly when the sum fits int32

  constexpr q32_sum() = default;
  // The sum of one term, v.
  constexpr explicit q32_sum(q32<F> v) : lo(v.raw) {}
  // The sum whose raw value is v.
  static constexpr q32_sum from_wide(std::int64_t v) {
    q32_sum s;
    s.lo = static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(v)));
    s.hi = static_cast<std::int32_t>((v - s.lo) >> 32);
    return s;
  }
  // true when the sum is a q32<F> value (then it is lo).
  [[nodiscard]] constexpr bool fits() const { return hi == 0; }
  // The raw sum as int64.
  [[nodiscard]] constexpr std::int64_t wide() const { return std::int64_t{hi} * (std::int64_t{1} << 32) + lo; }
  // The sum as q32<F>, clamped to its range; a clamp is counted in `sat`.
  [[nodiscard, gnu::always_inline]] constexpr q32<F> saturate(saturation_counter& sat) const {
    if (hi == 0) return q32<F>::from_raw(lo);
    sat.hit();
    return hi > 0 ? q32<F>::max() : q32<F>::min();
  }

  // The sum plus one more term, exactly.
  [[gnu::always_inline]] friend constexpr q32_sum operator+(q32_sum s, q32<F> v) {
    if (__builtin_add_overflow(s.lo, v.raw, &s.lo)) s.hi += v.raw < 0 ? -1 : 1;
    return s;
  }
  // The sum minus one more term, exactly.
  [[gnu::always_inline]] friend constexpr q32_sum operator-(q32_sum s, q32<F> v) {
    if (__builtin_sub_overflow(s.lo, v.raw, &s.lo)) s.hi += v.raw < 0 ? 1 : -1;
    return s;
  }
  // The sum of two sums, exactly.
  [[gnu::always_inline]] friend constexpr q32_sum operator+(q32_sum s, q32_sum t) {
    s.hi += t.hi;
    if (__builtin_add_overflow(s.lo, t.lo, &s.lo)) s.hi += t.lo < 0 ? -1 : 1;
    return s;
  }
};

template <int F>
// d·a rounded to nearest (ties toward +infinity), for a q30 coefficient
// 0 <= a <= 1 and |d| < 2^33 (a step's δ). A d that fits int32 is one
// round_mul_q30 (32-bit multiplies on armv6-m); larger ones multiply in
// 64 bits. Exact: the result is a sum, not yet clamped.
[[gnu::always_inline]] constexpr q32_sum<F> mul(q32_sum<F> d, q32<30> a) {
  if (d.fits()) return q32_sum<F>{q32<F>::from_raw(detail::round_mul_q30(d.lo, a.raw))};
  return q32_sum<F>::from_wide(detail::shift_round(d.wide() * a.raw, 30));
}

// d·w for a q16 weight 0 <= w <= 1 (a fuzzy neighbour's share of an
// update), rounded to nearest, ties toward +infinity; exact (|d| < 2^33,
// so d·w < 2^49), not yet clamped.
template <int F>
constexpr q32_sum<F> mul(q32_sum<F> d, q32<16> w) {
  return q32_sum<F>::from_wide(detail::shift_round(d.wide() * w.raw, 16));
}

template <int F>
// sum_j w_j v_j for q32<F> values v_j and q16 weights w_j (an interpolated
// value: the weights of a fuzzy state sum to one), exact in 64 bits for up
// to 2^15 terms; round() narrows it to q32<F>: to nearest, ties toward
// +infinity, saturating (counted).
struct weighted_sum {
  std::int64_t raw = 0;  // the sum in Q(F+16)

  // Adds w·v, exactly.
  constexpr void add(q32<F> v, q32<16> w) { raw += std::int64_t{v.raw} * w.raw; }
  // The sum as q32<F>, rounded, clamped and counted.
  [[nodiscard]] constexpr q32<F> round(saturation_counter& sat) const {
    return q32<F>::from_raw(detail::saturate_i32(detail::shift_round(raw, 16), sat));
  }
};

// 64-bit accumulator, Q(63-F).F. Used for ρ (acc32).
template <int F>
// A signed Q(63-F).F fixed-point accumulator: value = raw / 2^F.
struct q64 {
  static_assert(F >= 1 && F <= 40, "q64 needs 1..40 fractional bits");
  static constexpr int frac_bits = F;  // F, the fractional bits
  std::int64_t raw = 0;  // the stored integer, value * 2^F

  template <int G>
  // v widened exactly (G <= F).
  static constexpr q64 from_q32(q32<G> v) {
    static_assert(G <= F, "widening only");
    return q64{static_cast<std::int64_t>(v.raw) * (std::int64_t{1} << (F - G))};
  }
  // Rounded to nearest q32<G> (ties toward +infinity), saturated, counted.
  template <int G>
  [[nodiscard]] constexpr q32<G> to_q32(saturation_counter& sat) const {
    static_assert(G <= F, "narrowing only");
    const std::int64_t hi = raw >> (F - G);
    if (hi >= std::numeric_limits<std::int32_t>::max()) {  // avoids overflow in the rounding add
      return q32<G>{detail::saturate_i32(hi, sat)};
    }
    return q32<G>{detail::saturate_i32(detail::shift_round(raw, F - G), sat)};
  }
  // The value as a double (host helper).
  [[nodiscard]] constexpr double to_double() const {
    return static_cast<double>(raw) / static_cast<double>(std::int64_t{1} << F);
  }

  // Raw-value comparisons.
  friend constexpr bool operator==(q64, q64) = default;
  friend constexpr auto operator<=>(q64, q64) = default;  // raw-value ordering
};

// Q31.32: the ρ accumulator.
using acc32 = q64<32>;

// d·a in Q32 (a q16 term times a q30 rate, 0 <= a <= 1: the ρ increment),
// rounded to nearest, ties toward +infinity; exact, never saturates.
// 32-bit multiplies on armv6-m (detail::round_mul_q30_q32).
[[gnu::always_inline]] constexpr acc32 mul_acc(q16 d, q30 a) { return acc32{detail::round_mul_q30_q32(d.raw, a.raw)}; }

}  // namespace rprime::core
