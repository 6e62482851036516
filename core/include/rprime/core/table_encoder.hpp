// The paper's three-signal encoder with a per-millimetre table: the same
// states, φ, sets and degrees as three_signal_encoder, bit for bit, for
// every observation and every valid band configuration (exhaustive test in
// tests/core/table_encoder_test.cpp), in fewer instructions.
//
// Memory: one 32-bit word per mm over 0..5001 (20,008 bytes) beside the
// computing encoder. For hosts and large targets only: the Cortex-M builds
// keep three_signal_encoder (controller_ram_budget: 1.5 KB for the paper
// controller). The host's experiment::runtime_controller uses
// this encoder.
//
// Table word for reading m (0 <= m <= 5001):
//   degree.raw | set << 24 | set << 26 | set << 28
// where (set, degree) = fuzzy().classify_reading(m). Band 2's last mm + 1
// (at most 5001) stands for every reading above it and for invalid discs
// (farthest, degree 1): with the default bands the words in use are
// 0..1926, 7.7 KB, so the table stays in the L1 cache.
// The set is stored at the three shifts of three_signal_encoder's packed
// words, so masking a word keeps the left (bits 28-29), front (26-27) or
// right (24-25) copy: the masked sum is (L<<4 | F<<2 | R) << 24 plus the
// degree sum, as in three_signal_encoder::encode_state.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/fixed.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

// The two ways to the three signals' readings (both exact; the tests run
// both on every target):
//   scalar: the valid-mask test, front = min of discs 1..5, three clamps;
//   vector: the observation as eight 16-bit lanes (GCC/Clang generic
//           vectors: SSE2 on x86-64, NEON on AArch64): invalid discs set to
//           0xFFFF, every lane clamped, min of lanes 1..5 by three
//           shuffle-min steps; branch-free. Little-endian only (lane 7 is
//           valid_mask | bump << 8).
enum class table_path : std::uint8_t { scalar, vector };

// See above. Same compile-time interface as three_signal_encoder (see
// state_encoder.hpp), so controller<three_signal_table_encoder> works and
// its policy images are three_signal_encoder's (same id, same states).
class three_signal_table_encoder {
 public:
  static constexpr std::uint16_t state_count = three_signal_encoder::state_count;  // 65 table rows
  static constexpr std::uint16_t bump_state = three_signal_encoder::bump_state;  // 64
  static constexpr std::uint8_t signal_count = three_signal_encoder::signal_count;  // left, front, right
  static constexpr std::uint8_t id = three_signal_encoder::id;  // policy images: the paper encoder's
  // Table words: readings 0..fuzzy_max_mm, then one word for everything beyond.
  static constexpr std::size_t table_words = std::size_t{fuzzy_max_mm} + 2;
  // The path encode() and encode_state() take by default.
#if (defined(__SSE2__) || defined(__ARM_NEON)) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  static constexpr table_path native_path = table_path::vector;
#else
  static constexpr table_path native_path = table_path::scalar;
#endif

  // The default bands.
  three_signal_table_encoder() { fill(); }
  // With the bands of `f`.
  explicit three_signal_table_encoder(const fuzzy_encoder& f) : computing_(f) { fill(); }
  // With the bands of `e`.
  explicit three_signal_table_encoder(const three_signal_encoder& e) : computing_(e) { fill(); }

  // Rebuilds the table (5002 classifications). Returns: ok;
  // invalid_argument (encoder and table unchanged), as fuzzy_encoder::configure.
  status configure(const band_config& c) {
    if (computing_.configure(c) != status::ok) return status::invalid_argument;
    fill();
    return status::ok;
  }
  // The fuzzy encoder in use (its degrees() serve the interpolating variants).
  [[nodiscard]] const fuzzy_encoder& fuzzy() const { return computing_.fuzzy(); }
  // The computing encoder with the same bands (for fuzzy_neighbours()).
  [[nodiscard]] const three_signal_encoder& computing() const { return computing_; }

  // The table word of reading `m` (any 16-bit value; see above). Pure.
  [[nodiscard, gnu::always_inline]] std::uint32_t word(std::uint16_t m) const { return word_[index_of(m)]; }

  // three_signal_encoder::encode(obs), bit for bit. Pure, integer-only, ISR-safe, inlined.
  template <table_path Path = native_path>
  [[nodiscard, gnu::always_inline]] encoded_state encode(const observation& obs) const;
  // three_signal_encoder::encode_state(obs), bit for bit. Pure, integer-only, ISR-safe, inlined.
  template <table_path Path = native_path>
  [[nodiscard, gnu::always_inline]] state_phi encode_state(const observation& obs) const;
  // three_signal_encoder::neighbours(obs, keep, out) (state_encoder).
  std::uint8_t neighbours(const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) const {
    return computing_.neighbours(obs, keep, out);
  }

 private:
  using lanes = std::uint16_t __attribute__((vector_size(16)));  // eight 16-bit lanes
  using signed_lanes = std::int16_t __attribute__((vector_size(16)));
  static constexpr std::uint32_t left_mask = 0x3001FFFFu;   // set << 28 | degree
  static constexpr std::uint32_t front_mask = 0x0C01FFFFu;  // set << 26 | degree
  static constexpr std::uint32_t right_mask = 0x0301FFFFu;  // set << 24 | degree

  // m, or beyond_ when m > beyond_ (every such reading is farthest with degree 1).
  [[gnu::always_inline]] std::uint16_t index_of(std::uint16_t m) const { return m < beyond_ ? m : beyond_; }
  struct masked_words {
    std::uint32_t left, front, right;  // word & left_mask, front_mask, right_mask
  };
  // The three signals' masked words; their sum is (L<<4 | F<<2 | R) << 24 | degree sum.
  template <table_path Path>
  [[gnu::always_inline]] masked_words classify(const observation& obs) const;
  // floor((sum + 1) / 3) = mean_of<3>(sum) for sum < 2^31 (ceil(2^33 / 3)
  // = 0xAAAAAAAB overshoots 2^33 / 3 by 1/3, so the product's error stays
  // below 2^33 / 3 for x < 2^32; checked against mean_of<3> in the test).
  [[gnu::always_inline]] static constexpr q16 phi_of(std::uint32_t degree_sum) {
    constexpr std::uint64_t magic = 0xAAAAAAABu;
    const std::uint64_t x = std::uint64_t{degree_sum} + 1u;
    return q16::from_raw(static_cast<std::int32_t>((x * magic) >> 33));
  }
  void fill() {
    const fuzzy_encoder& f = computing_.fuzzy();
    for (std::size_t m = 0; m < table_words; ++m) {
      const std::uint32_t p = f.classify_packed<24>(static_cast<std::uint16_t>(m));
      word_[m] = (p & 0x1FFFFu) | ((p >> 24) * 0x15u) << 24;
    }
    // Band 2's last mm + 1 (<= 5001): farthest with degree 1, as every reading above it.
    beyond_ = static_cast<std::uint16_t>(f.config().boundary_mm[2] + f.config().half_width_mm[2] + 1u);
    for (int i = 0; i < 8; ++i) clamp_[i] = static_cast<std::int16_t>(beyond_ ^ 0x8000u);
  }

  signed_lanes clamp_{};  // beyond_ ^ 0x8000 in every lane (vector path: a signed min)
  three_signal_encoder computing_{};
  std::uint16_t beyond_ = 0;  // see index_of
  std::uint32_t word_[table_words]{};
};

template <>
inline three_signal_table_encoder::masked_words three_signal_table_encoder::classify<table_path::scalar>(
    const observation& obs) const {
  // Invalid discs read 0xFFFF: index beyond_, farthest with degree 1.
  const three_signal_encoder::signal_readings m = three_signal_encoder::readings(obs);
  return {word(m.left) & left_mask, word(m.front) & front_mask, word(m.right) & right_mask};
}

template <>
inline three_signal_table_encoder::masked_words three_signal_table_encoder::classify<table_path::vector>(
    const observation& obs) const {
  static_assert(sizeof(observation) == 16 && offsetof(observation, valid_mask) == 14, "lane 7 = valid_mask | bump << 8");
  lanes x;
  __builtin_memcpy(&x, &obs, sizeof x);
  // Invalid discs to 0xFFFF: lane i's valid bit (lane 7: bit "0", always set to 0xFFFF).
  const lanes valid = __builtin_shufflevector(x, x, 7, 7, 7, 7, 7, 7, 7, 7);
  const lanes bit = {1, 2, 4, 8, 16, 32, 64, 0};
  x |= reinterpret_cast<lanes>((valid & bit) == 0);
  // Unsigned min(x, beyond_) as a signed min of the biased lanes; the
  // clamped lanes are <= 5001 (signed-positive) once unbiased.
  const lanes bias = {0x8000, 0x8000, 0x8000, 0x8000, 0x8000, 0x8000, 0x8000, 0x8000};
  signed_lanes y = reinterpret_cast<signed_lanes>(x ^ bias);
  y = y < clamp_ ? y : clamp_;
  const signed_lanes m = reinterpret_cast<signed_lanes>(reinterpret_cast<lanes>(y) ^ bias);
  // Front: lanes 0, 6 and 7 out of the way (>= 0x7FFF), then min of eight.
  signed_lanes f = m | signed_lanes{0x7FFF, 0, 0, 0, 0, 0, 0x7FFF, 0x7FFF};
  signed_lanes s = __builtin_shufflevector(f, f, 4, 5, 6, 7, 0, 1, 2, 3);
  f = f < s ? f : s;
  s = __builtin_shufflevector(f, f, 2, 3, 0, 1, 6, 7, 4, 5);
  f = f < s ? f : s;
  s = __builtin_shufflevector(f, f, 1, 0, 3, 2, 4, 5, 6, 7);
  f = f < s ? f : s;
  const auto l = static_cast<std::uint16_t>(m[0]);
  const auto fr = static_cast<std::uint16_t>(f[0]);
  const auto r = static_cast<std::uint16_t>(m[6]);
  return {word_[l] & left_mask, word_[fr] & front_mask, word_[r] & right_mask};
}

template <table_path Path>
inline state_phi three_signal_table_encoder::encode_state(const observation& obs) const {
  const masked_words w = classify<Path>(obs);
  const std::uint32_t sum = w.left + w.front + w.right;
  const auto state = static_cast<std::uint16_t>(sum >> 24);
  return {obs.bump ? bump_state : state, phi_of(sum & 0xFFFFFFu), obs.bump};
}

template <table_path Path>
inline encoded_state three_signal_table_encoder::encode(const observation& obs) const {
  const masked_words w = classify<Path>(obs);
  const std::uint32_t degree_sum = (w.left + w.front + w.right) & 0xFFFFFFu;
  return three_signal_encoder::unpack(w.left, w.front, w.right, phi_of(degree_sum), obs.bump);
}

static_assert(state_encoder<three_signal_table_encoder>);

// The paper's controller with the table encoder: the host configuration.
using table_paper_controller = controller<three_signal_table_encoder>;
template <>
// 1.5 KB of agent and table plus the 20 KB encoder table.
inline constexpr std::size_t controller_ram_budget<three_signal_table_encoder> = 1536 + 20 * 1024;
static_assert(fits_ram_budget<three_signal_table_encoder>(), "table paper controller over its RAM budget");

}  // namespace rprime::core
