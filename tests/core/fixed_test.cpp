// q32 / q64 arithmetic: compile-time checks (these also run under every
// cross compiler) plus runtime checks of the saturation counting.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "rprime/core/crc32.hpp"
#include "rprime/core/fixed.hpp"

using namespace rprime::core;

namespace {
constexpr std::int32_t i32_max = std::numeric_limits<std::int32_t>::max();
constexpr std::int32_t i32_min = std::numeric_limits<std::int32_t>::min();

constexpr std::uint32_t sat_after_add(q16 a, q16 b) {
  saturation_counter s;
  (void)add(a, b, s);
  return s.count;
}
constexpr q16 add_nosat(q16 a, q16 b) {
  saturation_counter s;
  return add(a, b, s);
}
constexpr q16 sub_nosat(q16 a, q16 b) {
  saturation_counter s;
  return sub(a, b, s);
}
template <int F, int G>
constexpr q32<F> mul_nosat(q32<F> a, q32<G> b) {
  saturation_counter s;
  return mul(a, b, s);
}
template <int F, int G>
constexpr std::uint32_t sat_after_mul(q32<F> a, q32<G> b) {
  saturation_counter s;
  (void)mul(a, b, s);
  return s.count;
}
}  // namespace

// Representation.
static_assert(q16::one().raw == 65536);
static_assert(q30::one().raw == (1 << 30));
static_assert(q16::from_int(100).raw == 100 * 65536);
static_assert(q16::from_int(-700).raw == -700 * 65536);
static_assert([] {  // the saturating form clamps and counts
  saturation_counter s;
  return q16::from_int(40000, s).raw == i32_max && s.count == 1;
}());
static_assert(q16::from_ratio(1, 3).raw == 21845);    // 21845.33 -> 21845
static_assert(q16::from_ratio(2, 3).raw == 43691);    // 43690.67 -> 43691
static_assert(q16::from_ratio(-1, 2).raw == -32768);
static_assert(q16::from_ratio(1, -2).raw == -32768);
static_assert(q30::from_ratio(1, 1000).raw == 1073742);  // 1073741.824
// One rounding rule: ties toward +infinity, for from_ratio and from_double too.
static_assert(q16::from_ratio(1, 131072).raw == 1);    // +0.5 raw -> 1
static_assert(q16::from_ratio(-1, 131072).raw == 0);   // -0.5 raw -> 0
static_assert(q16::from_ratio(-3, 131072).raw == -1);  // -1.5 raw -> -1
static_assert(q16::from_ratio(3, -131072).raw == -1);
static_assert(q16::from_double(0.5 / 65536).raw == 1);
static_assert(q16::from_double(-0.5 / 65536).raw == 0);
static_assert(q16::from_double(-1.5 / 65536).raw == -1);
static_assert(q16::from_double(-2.5 / 65536).raw == -2);
static_assert(q16::from_double(0.5).raw == 32768);
static_assert(q16::from_double(-0.5).raw == -32768);
static_assert(q16::from_double(1.0 / 65536 * 0.49).raw == 0);
static_assert(q16::from_double(1.0 / 65536 * 0.51).raw == 1);
static_assert(q16::from_double(1e9).raw == i32_max);
static_assert(q16::from_double(-1e9).raw == i32_min);
static_assert(q_lit<30>(0.2).raw == 214748365);  // 214748364.8
static_assert(q16::from_raw(98304).to_double() == 1.5);
static_assert(q16::from_raw(98304).round_to_int() == 2);     // 1.5 -> 2 (ties up)
static_assert(q16::from_raw(-98304).round_to_int() == -1);   // -1.5 -> -1 (ties toward +inf)
static_assert(q16::from_raw(-98305).round_to_int() == -2);

// Saturating add/sub, counted.
static_assert(add_nosat(q16::from_int(100), q16::from_int(-50)) == q16::from_int(50));
static_assert(sub_nosat(q16::from_int(-700), q16::from_int(100)) == q16::from_int(-800));
static_assert(add_nosat(q16::max(), q16::from_raw(1)) == q16::max());
static_assert(sub_nosat(q16::min(), q16::from_raw(1)) == q16::min());
static_assert(sat_after_add(q16::max(), q16::from_raw(1)) == 1);
static_assert(sat_after_add(q16::max(), q16::from_raw(0)) == 0);
static_assert(sat_after_add(q16::min(), q16::from_raw(-1)) == 1);

// Multiplication: round to nearest, ties toward +infinity.
static_assert(mul_nosat(q16{1}, q16{1 << 15}).raw == 1);    // 0.5 raw -> 1
static_assert(mul_nosat(q16{-1}, q16{1 << 15}).raw == 0);   // -0.5 raw -> 0
static_assert(mul_nosat(q16{3}, q16{1 << 15}).raw == 2);    // 1.5 -> 2
static_assert(mul_nosat(q16{-3}, q16{1 << 15}).raw == -1);  // -1.5 -> -1
static_assert(mul_nosat(q16{1}, q16{(1 << 15) - 1}).raw == 0);
static_assert(mul_nosat(q16::from_int(-700), q16::from_ratio(3, 4)) == q16::from_int(-525));
static_assert(mul_nosat(q16::from_int(100), q30::from_ratio(1, 5)).raw == 6553600 / 5);
static_assert(mul_nosat(q16::from_int(200), q16::from_int(200)) == q16::max());
static_assert(sat_after_mul(q16::from_int(200), q16::from_int(200)) == 1);
static_assert(sat_after_mul(q16::from_int(-200), q16::from_int(200)) == 1);
static_assert(sat_after_mul(q16::from_int(100), q16::from_int(300)) == 0);

// The wide accumulator keeps increments far below q16 resolution.
static_assert(acc32::from_q32(q16::one()).raw == (std::int64_t{1} << 32));
static_assert([] {
  // β = 1e-5 times a δ of 0.1: 1e-6, below q16's 1.5e-5 step, still moves acc32.
  const std::int64_t beta = q30::from_ratio(1, 100000).raw;  // Q30
  const std::int64_t delta = q16::from_ratio(1, 10).raw;     // Q16
  const std::int64_t inc = detail::shift_round(delta * beta, 14);  // Q46 -> Q32
  return inc > 0 && mul_nosat(q16::from_ratio(1, 10), q30::from_ratio(1, 100000)).raw == 0;
}());
static_assert([] {
  saturation_counter s;
  const acc32 a{(std::int64_t{3} << 31)};  // 1.5
  return a.to_q32<16>(s).raw == 98304 && s.count == 0;
}());
static_assert([] {
  saturation_counter s;
  const acc32 a{std::numeric_limits<std::int64_t>::max()};
  return a.to_q32<16>(s) == q16::max() && s.count == 1;
}());

// CRC-32 check value.
static_assert([] {
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  return crc32(msg, sizeof msg) == 0xCBF43926u;
}());
static_assert(crc32(nullptr, 0) == 0);

// Trapping conversions: a value that does not fit is not a constant
// expression, so it cannot compile where a constant is needed.
template <std::int32_t V>
concept int_fits_q16 = requires { typename std::integral_constant<std::int32_t, q16::from_int(V).raw>; };
template <std::int64_t N, std::int64_t D>
concept ratio_fits_q16 = requires { typename std::integral_constant<std::int32_t, q16::from_ratio(N, D).raw>; };
static_assert(int_fits_q16<32767>);
static_assert(int_fits_q16<-32768>);
static_assert(!int_fits_q16<32768>);
static_assert(!int_fits_q16<-32769>);
static_assert(ratio_fits_q16<65535, 2>);
static_assert(!ratio_fits_q16<65536, 2>);

TEST_CASE("saturating conversions clamp and count", "[core][fixed]") {
  saturation_counter sat;
  CHECK(q16::from_int(40000, sat) == q16::max());
  CHECK(q16::from_int(-40000, sat) == q16::min());
  CHECK(q16::from_ratio(1, 1, sat) == q16::one());
  CHECK(sat.count == 2);
  CHECK(q16::from_ratio(65536, 1, sat) == q16::max());
  CHECK(q16::from_ratio(-65537, 1, sat) == q16::min());
  CHECK(sat.count == 4);
}

TEST_CASE("saturating arithmetic counts every clamp", "[core][fixed]") {
  saturation_counter s;
  q16 v = q16::from_int(32000);
  for (int i = 0; i < 10; ++i) v = add(v, q16::from_int(100), s);
  CHECK(v == q16::max());
  CHECK(s.count == 3);  // 32100..32700 fit; 32800, 32900, 33000 clamp
  v = mul(v, q16::from_int(-2), s);
  CHECK(v == q16::min());
  CHECK(s.count == 4);
}

TEST_CASE("the saturation counter is sticky at its maximum", "[core][fixed]") {
  saturation_counter s;
  s.count = std::numeric_limits<std::uint32_t>::max() - 1;
  s.hit();
  s.hit();
  CHECK(s.count == std::numeric_limits<std::uint32_t>::max());
}

TEST_CASE("mul rounds to nearest against a double reference", "[core][fixed]") {
  saturation_counter s;
  std::uint32_t x = 12345;
  for (int i = 0; i < 20000; ++i) {
    x = x * 1664525u + 1013904223u;
    const auto a = static_cast<std::int32_t>(x) >> 9;  // |a| < 2^22: ~±64 in q16
    x = x * 1664525u + 1013904223u;
    const auto b = static_cast<std::int32_t>(x) >> 9;
    const q16 p = mul(q16{a}, q16{b}, s);
    const double exact = static_cast<double>(a) * static_cast<double>(b) / 65536.0;
    CHECK(static_cast<double>(p.raw) - exact <= 0.5);
    CHECK(static_cast<double>(p.raw) - exact > -0.5);
  }
  CHECK(s.count == 0);
}

namespace {

// How many of (d, a) over ds x as, then 200,000 pseudo-random pairs (d any
// int32, a in [0, 2^30], an LCG from `seed`), give `split` or `fast` a
// result other than `reference`.
template <class Split, class Fast, class Reference, std::size_t Nd, std::size_t Na>
int mismatches(const std::int32_t (&ds)[Nd], const std::int32_t (&as)[Na], std::uint32_t seed, Split split, Fast fast,
               Reference reference) {
  int differ = 0;
  const auto check = [&](std::int32_t d, std::int32_t a) {
    differ += split(d, a) != reference(d, a) ? 1 : 0;
    differ += fast(d, a) != reference(d, a) ? 1 : 0;
  };
  for (const std::int32_t d : ds) {
    for (const std::int32_t a : as) check(d, a);
  }
  std::uint32_t x = seed;
  for (int i = 0; i < 200000; ++i) {
    x = x * 1664525u + 1013904223u;
    const auto d = static_cast<std::int32_t>(x);
    x = x * 1664525u + 1013904223u;
    check(d, static_cast<std::int32_t>(x % ((1u << 30) + 1u)));
  }
  return differ;
}

}  // namespace

TEST_CASE("round_mul_q30 equals the 64-bit rounded product", "[core][fixed]") {
  const auto reference = [](std::int32_t d, std::int32_t a) {
    return static_cast<std::int32_t>((std::int64_t{d} * a + (std::int64_t{1} << 29)) >> 30);
  };
  // Edges of both operands, then a pseudo-random sweep.
  const std::int32_t ds[] = {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min() + 1,
                             -65537, -65536, -65535, -32768, -2, -1, 0, 1, 2, 32767, 65535, 65536, 65537,
                             std::numeric_limits<std::int32_t>::max() - 1, std::numeric_limits<std::int32_t>::max()};
  const std::int32_t as[] = {0, 1, 2, 16383, 16384, 65535, 65536, 65537, 214748365, (1 << 29) - 1, 1 << 29,
                             (1 << 30) - 1, 1 << 30};
  CHECK(mismatches(ds, as, 1, detail::round_mul_q30_split, detail::round_mul_q30, reference) == 0);
}

TEST_CASE("round_mul_q30_q32 equals the 64-bit product rounded to Q32", "[core][fixed]") {
  const auto reference = [](std::int32_t d, std::int32_t a) {
    return detail::shift_round(std::int64_t{d} * a, 14);
  };
  const std::int32_t ds[] = {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min() + 1,
                             -65537, -65536, -65535, -32768, -8193, -8192, -2, -1, 0, 1, 2, 8191, 8192, 32767,
                             65535, 65536, 65537, std::numeric_limits<std::int32_t>::max() - 1,
                             std::numeric_limits<std::int32_t>::max()};
  const std::int32_t as[] = {0, 1, 2, 16383, 16384, 65535, 65536, 65537, 1073742, 214748365, (1 << 29) - 1,
                             1 << 29, (1 << 30) - 65536, (1 << 30) - 1, 1 << 30};
  CHECK(mismatches(ds, as, 7, detail::round_mul_q30_q32_split, detail::round_mul_q30_q32, reference) == 0);
}

// q32_sum is exact: compile-time checks (the cross builds run them too).
static_assert((q32_sum<16>{q16::max()} + q16::max()).wide() == 2 * std::int64_t{std::numeric_limits<std::int32_t>::max()});
static_assert((q32_sum<16>{q16::min()} - q16::max()).wide() ==
              std::int64_t{std::numeric_limits<std::int32_t>::min()} - std::numeric_limits<std::int32_t>::max());
static_assert((q32_sum<16>{q16::max()} + q16::max() - q16::max()).fits());
static_assert(q32_sum<16>::from_wide(-(std::int64_t{1} << 33) - 5).wide() == -(std::int64_t{1} << 33) - 5);

TEST_CASE("q32_sum adds exactly and saturates only when narrowed", "[core][fixed]") {
  std::uint32_t x = 12345;
  const auto next = [&] {
    x = x * 1664525u + 1013904223u;
    return static_cast<std::int32_t>(x);
  };
  int differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int32_t a = next();
    const std::int32_t b = next();
    const std::int32_t c = next();
    const std::int32_t d = (i % 3 == 0) ? std::numeric_limits<std::int32_t>::min() : next();
    const std::int64_t exact = std::int64_t{a} - b + c - d;
    const q32_sum<16> s = q32_sum<16>{q16::from_raw(a)} - q16::from_raw(b) + q16::from_raw(c) - q16::from_raw(d);
    differ += s.wide() != exact ? 1 : 0;
    differ += (s + s).wide() != 2 * exact ? 1 : 0;
    differ += s.fits() != (exact >= std::numeric_limits<std::int32_t>::min() &&
                           exact <= std::numeric_limits<std::int32_t>::max())
                  ? 1
                  : 0;
    saturation_counter sat;
    saturation_counter sat_ref;
    differ += s.saturate(sat).raw != detail::saturate_i32(exact, sat_ref) ? 1 : 0;
    differ += sat.count != sat_ref.count ? 1 : 0;
    // d·α rounded: the 32-bit path when the sum fits, 64-bit otherwise.
    const q30 alpha = q30::from_raw(static_cast<std::int32_t>(static_cast<std::uint32_t>(next()) % ((1u << 30) + 1u)));
    differ += mul(s, alpha).wide() != detail::shift_round(exact * alpha.raw, 30) ? 1 : 0;
  }
  CHECK(differ == 0);
}

TEST_CASE("mul_unit equals mul for weights in [0, 1]", "[core][fixed]") {
  std::uint32_t x = 99;
  int differ = 0;
  for (int i = 0; i < 200000; ++i) {
    x = x * 1664525u + 1013904223u;
    const auto a = q16::from_raw(static_cast<std::int32_t>(x));
    x = x * 1664525u + 1013904223u;
    const auto b = q16::from_raw(static_cast<std::int32_t>(x % (q16::one_raw + 1u)));
    saturation_counter s1;
    saturation_counter s2;
    differ += mul_unit(a, b, s1) != mul(a, b, s2) ? 1 : 0;
    differ += s1.count + s2.count != 0 ? 1 : 0;
  }
  saturation_counter sat;
  CHECK(mul_unit(q16::max(), q16::one(), sat) == q16::max());
  CHECK(mul_unit(q16::min(), q16::one(), sat) == q16::min());
  CHECK(mul_unit(q16::from_int(3), q16::from_int(2), sat) == q16::from_int(6));  // b > 1: mul()
  CHECK(sat.count == 0);
  CHECK(differ == 0);
}

TEST_CASE("crc32 is incremental", "[core][crc]") {
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  std::uint32_t st = crc32_init;
  st = crc32_update(st, msg, 4);
  st = crc32_update(st, msg + 4, 5);
  CHECK(crc32_final(st) == 0xCBF43926u);
  const std::uint8_t zeros[32]{};
  CHECK(crc32(zeros, sizeof zeros) == 0x190A55ADu);
}
