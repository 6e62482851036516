// The fuzzy range encoder: four trapezoidal membership functions over a
// sonar range in millimetres (the paper's classes 200-450, 451-900,
// 901-1675 and 1676-5000 mm).
//
// Shapes. Transition band i (i = 0, 1, 2) spans
// [boundary_mm[i] - half_width_mm[i], boundary_mm[i] + half_width_mm[i]].
// Inside it the lower set falls linearly from 1 to 0 and the upper set rises
// from 0 to 1, so neighbours cross at degree 0.5 exactly at the boundary.
// Outside every band exactly one set has degree 1. Defaults: boundaries
// 450/900/1675 mm, half-widths 75/150/250 mm (each band about a third of
// the narrower neighbouring class).
//
// Inputs. The range is clamped to [200, 5000] mm first: below 200 is
// nearest with degree 1, above 5000 is farthest with degree 1. A reading
// flagged invalid (no echo, stale, failed disc) is farthest with degree 1.
// A *valid* 0 mm reading is below 200, hence nearest 1: backends must flag
// "no echo" as invalid rather than report 0.
//
// Winner. The set with the larger degree wins; at an exact tie (the
// boundary itself, degree 0.5) the nearer set wins. The winner is decided by
// integer comparison with the boundary, so the tie rule is exact.
#pragma once

#include <cstdint>
#include <type_traits>

#include "rprime/core/fixed.hpp"
#include "rprime/core/status.hpp"

namespace rprime::core {

// The four range classes, nearest first. Values are part of the state number.
enum class fuzzy_set : std::uint8_t { nearest = 0, near = 1, far = 2, farthest = 3 };
// Number of fuzzy sets.
inline constexpr std::uint8_t fuzzy_set_count = 4;

// Name of a set. Never nullptr.
constexpr const char* to_string(fuzzy_set s) {
  switch (s) {
    case fuzzy_set::nearest: return "nearest";
    case fuzzy_set::near: return "near";
    case fuzzy_set::far: return "far";
    case fuzzy_set::farthest: return "farthest";
  }
  return "?";
}

inline constexpr std::uint16_t fuzzy_min_mm = 200;   // readings below: nearest, degree 1
inline constexpr std::uint16_t fuzzy_max_mm = 5000;  // readings above: farthest, degree 1

// The three transition bands between the four sets (see above).
struct band_config {
  std::uint16_t boundary_mm[3]{450, 900, 1675};  // band centres, mm, strictly increasing
  std::uint16_t half_width_mm[3]{75, 150, 250};  // band half-widths, mm, >= 1
  // Field-wise equality.
  friend constexpr bool operator==(const band_config&, const band_config&) = default;
};

// nullptr when `c` is valid; otherwise a constant string saying what is
// wrong. Rules: every half-width >= 1; boundaries strictly increasing;
// band 0 starts at or above 200 mm and band 2 ends at or below 5000 mm;
// neighbouring bands do not overlap (band i ends at or before band i+1
// starts), so near and far each reach degree 1 somewhere.
const char* describe_invalid(const band_config& c);

// Returns: ok; invalid_argument when describe_invalid(c) != nullptr.
status validate(const band_config& c);

// The winning set of one reading and its degree.
struct membership {
  fuzzy_set set = fuzzy_set::farthest;  // the winning set
  q16 degree = q16::one();  // degree of `set`, in [0.5, 1]
};

// Degrees of all four sets for one reading; at most two are non-zero and
// they sum to exactly 1.
struct set_degrees {
  q16 degree[fuzzy_set_count]{};  // indexed by fuzzy_set
};

namespace detail {
// round(2^32 / 2w): the rise per mm of a band's upper set, in 2^-32 units.
// 32-bit division only: 2^32 + w = 0xFFFFFFFF + (w + 1), and
// 0xFFFFFFFF = q·2w + r with r < 2w, so the quotient is q or q + 1.
// pre: half_width >= 1.
constexpr std::uint32_t band_slope(std::uint16_t half_width) {
  const std::uint32_t w = half_width;
  const std::uint32_t two_w = 2u * w;
  const std::uint32_t q = 0xFFFFFFFFu / two_w;
  const std::uint32_t r = 0xFFFFFFFFu - q * two_w;
  return q + (r + w + 1u >= two_w ? 1u : 0u);
}
}  // namespace detail

// Classifies a range into a fuzzy set and degree (see above). Pure, integer-only.
class fuzzy_encoder {
 public:
  // The default bands (slopes computed at compile time: no division at run time).
  constexpr fuzzy_encoder() = default;

  // Returns: an encoder for `c`; invalid_argument when validate(c) fails.
  static result<fuzzy_encoder> make(const band_config& c);

  // Reconfigures. Returns: ok; invalid_argument (encoder unchanged).
  status configure(const band_config& c);

  // The bands in use.
  [[nodiscard]] const band_config& config() const { return config_; }

  // The winning set and its degree. Constant time, integer only, no
  // division. ISR-safe (pure).
  [[nodiscard]] membership classify(std::uint16_t mm, bool valid) const;

  // All four degrees (same clamping and invalid rule as classify).
  [[nodiscard]] set_degrees degrees(std::uint16_t mm, bool valid) const;

 private:
  // pre: c is valid.
  constexpr fuzzy_encoder(const band_config& c, int /*unchecked*/)
      : config_(c),
        slope_{detail::band_slope(c.half_width_mm[0]), detail::band_slope(c.half_width_mm[1]), detail::band_slope(c.half_width_mm[2])},
        lo_{lo_of(c, 0), lo_of(c, 1), lo_of(c, 2)},
        hi_{hi_of(c, 0), hi_of(c, 1), hi_of(c, 2)} {}
  // Band i's first and last mm. pre: c is valid (so 200 <= lo, hi <= 5000).
  static constexpr std::uint16_t lo_of(const band_config& c, int i) {
    return static_cast<std::uint16_t>(c.boundary_mm[i] - c.half_width_mm[i]);
  }
  static constexpr std::uint16_t hi_of(const band_config& c, int i) {
    return static_cast<std::uint16_t>(c.boundary_mm[i] + c.half_width_mm[i]);
  }

 public:
  // classify(mm, valid) == classify_reading(valid ? mm : 0xFFFF): below 200
  // mm is below band 0 and above 5000 mm is above band 2, so no clamp is
  // needed, and 0xFFFF (invalid) is farthest with degree 1. The degree is
  // always 2^15 + r with r in [0, 2^15] (see the proof in the body).
  [[nodiscard, gnu::always_inline]] constexpr membership classify_reading(std::uint16_t m) const {
    const std::uint32_t p = classify_packed<24>(m);
    return {static_cast<fuzzy_set>(p >> 24), q16::from_raw(static_cast<std::int32_t>(p & 0xFFFFFFu))};
  }

  // classify_reading(m) in one word: degree.raw | set << Shift (the degree
  // is at most 2^16, so Shift >= 17 keeps the fields apart). Encoders add
  // the words of several signals at distinct shifts: the low bits then sum
  // the degrees and the high bits hold the state number.
  template <unsigned Shift>
  [[nodiscard, gnu::always_inline]] constexpr std::uint32_t classify_packed(std::uint16_t m) const {
    static_assert(Shift >= 17 && Shift <= 30, "the set needs 2 bits above the 17-bit degree");
    constexpr std::uint32_t one = 1u << 16;  // degree 1
    // Seven zones in mm order: nearest | band 0 | near | band 1 | far |
    // band 2 | farthest. Beyond band 2 is tested first: it is most of the
    // sonar's range (1926..5000 mm with the default bands) and where invalid
    // discs (0xFFFF) fall; the other six zones by bisection, so at most four
    // comparisons and no loop.
    std::uint32_t i = 0;  // the band m is in
    if (m > hi_[2]) return (3u << Shift) | one;
    if (m < lo_[1]) {
      if (m < lo_[0]) return one;  // nearest
      if (m > hi_[0]) return (1u << Shift) | one;  // near
    } else if (m <= hi_[1]) {
      i = 1;
    } else if (m < lo_[2]) {
      return (2u << Shift) | one;  // far
    } else {
      i = 2;
    }
    const std::uint32_t b = config_.boundary_mm[i];
    const std::uint32_t x = m;
    const bool lower = x <= b;
    const std::uint32_t mag = lower ? b - x : x - b;
    // The winner's degree is 1/2 + mag/2w rounded: the lower set's
    // 1 - (1/2 - r) below the boundary, the upper set's 1/2 + r above.
    // 32-bit exact: mag <= w and slope <= 2^32/2w + 1/2, so
    // mag * slope + 2^15 <= 2^31 + w/2 + 2^15 < 2^32, and
    // r <= 2^15 + (w/2 + 2^15) / 2^16 < 2^15 + 1: no clamp needed.
    const std::uint32_t r = (mag * slope_[i] + (1u << 15)) >> 16;
    return ((lower ? i : i + 1) << Shift) | ((1u << 15) + r);
  }

 private:
  band_config config_{};
  std::uint32_t slope_[3]{std::integral_constant<std::uint32_t, detail::band_slope(band_config{}.half_width_mm[0])>::value,
                          std::integral_constant<std::uint32_t, detail::band_slope(band_config{}.half_width_mm[1])>::value,
                          std::integral_constant<std::uint32_t, detail::band_slope(band_config{}.half_width_mm[2])>::value};
  std::uint16_t lo_[3]{lo_of(band_config{}, 0), lo_of(band_config{}, 1), lo_of(band_config{}, 2)};  // band starts, mm
  std::uint16_t hi_[3]{hi_of(band_config{}, 0), hi_of(band_config{}, 1), hi_of(band_config{}, 2)};  // band ends, mm
};

inline membership fuzzy_encoder::classify(std::uint16_t mm, bool valid) const {
  return classify_reading(valid ? mm : std::uint16_t{0xFFFF});
}

}  // namespace rprime::core
