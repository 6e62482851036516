// The paper's three-signal encoder with a per-millimetre table: the same
// states, φ, sets and degrees as three_signal_encoder, bit for bit, for
// every observation and every valid band configuration (exhaustive test in
// tests/core/table_encoder_test.cpp), in fewer instructions.
//
// Memory: one 32-bit word per mm over 0..5001 (20,008 bytes) beside the
// computing encoder. For hosts and large targets only: the Cortex-M builds
// keep three_signal_encoder (controller_ram_budget: 1.5 KB for the paper
// controller). The host controller (targets/host, host::controller) uses
// this encoder.
//
// Table word for reading m (0 <= m <= 5001):
//   degree.raw | set << 24 | set << 26 | set << 28
// where (set, degree) = fuzzy().classify_reading(m), and m = 5001 stands for
// every reading above 5000 mm and for invalid discs (farthest, degree 1).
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
  [[nodiscard, gnu::always_inline]] encoded_state encode(const observation& obs) const;
  // three_signal_encoder::encode_state(obs), bit for bit. Pure, integer-only, ISR-safe, inlined.
  [[nodiscard, gnu::always_inline]] state_phi encode_state(const observation& obs) const;

 private:
  static constexpr std::uint32_t left_mask = 0x3001FFFFu;   // set << 28 | degree
  static constexpr std::uint32_t front_mask = 0x0C01FFFFu;  // set << 26 | degree
  static constexpr std::uint32_t right_mask = 0x0301FFFFu;  // set << 24 | degree
  static constexpr std::uint16_t beyond = fuzzy_max_mm + 1;  // the word of every reading > 5000

  [[gnu::always_inline]] static constexpr std::uint16_t index_of(std::uint16_t m) { return m < beyond ? m : beyond; }
  struct masked_words {
    std::uint32_t left, front, right;  // word & left_mask, front_mask, right_mask
  };
  // The three signals' masked words; their sum is (L<<4 | F<<2 | R) << 24 | degree sum.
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
    for (std::size_t m = 0; m < table_words; ++m) {
      const std::uint32_t p = computing_.fuzzy().classify_packed<24>(static_cast<std::uint16_t>(m));
      word_[m] = (p & 0x1FFFFu) | ((p >> 24) * 0x15u) << 24;
    }
  }

  three_signal_encoder computing_{};
  std::uint32_t word_[table_words]{};
};

inline three_signal_table_encoder::masked_words three_signal_table_encoder::classify(const observation& obs) const {
  // Invalid discs read 0xFFFF (index `beyond`: farthest, degree 1), so the
  // front is the plain minimum of discs 1..5, as in three_signal_encoder.
  const std::uint16_t* v = obs.range_mm;
  std::uint16_t masked[sonar_count];
  if ((obs.valid_mask & 0x7Fu) != 0x7Fu) {
    const unsigned valid = obs.valid_mask;
    for (unsigned d = 0; d < sonar_count; ++d) {
      masked[d] = static_cast<std::uint16_t>(obs.range_mm[d] | ((((valid >> d) & 1u) - 1u) & 0xFFFFu));
    }
    v = masked;
  }
  // cppcheck-suppress uninitvar ; v is masked only after the loop above filled every element
  std::uint16_t front = v[1];
  for (unsigned d = 2; d <= 5; ++d) front = v[d] < front ? v[d] : front;
  return {word(v[0]) & left_mask, word(front) & front_mask, word(v[6]) & right_mask};
}

inline state_phi three_signal_table_encoder::encode_state(const observation& obs) const {
  const masked_words w = classify(obs);
  const std::uint32_t sum = w.left + w.front + w.right;
  const auto state = static_cast<std::uint16_t>(sum >> 24);
  return {obs.bump ? bump_state : state, phi_of(sum & 0xFFFFFFu), obs.bump};
}

inline encoded_state three_signal_table_encoder::encode(const observation& obs) const {
  const masked_words w = classify(obs);
  constexpr std::uint32_t degree_mask = 0x1FFFFu;
  encoded_state out{};
  out.signal_count = signal_count;
  out.set[0] = static_cast<fuzzy_set>(w.left >> 28);
  out.set[1] = static_cast<fuzzy_set>(w.front >> 26);
  out.set[2] = static_cast<fuzzy_set>(w.right >> 24);
  out.degree[0] = q16::from_raw(static_cast<std::int32_t>(w.left & degree_mask));
  out.degree[1] = q16::from_raw(static_cast<std::int32_t>(w.front & degree_mask));
  out.degree[2] = q16::from_raw(static_cast<std::int32_t>(w.right & degree_mask));
  const std::uint32_t sum = w.left + w.front + w.right;
  out.phi = phi_of(sum & 0xFFFFFFu);
  out.bump = obs.bump;
  out.state = obs.bump ? bump_state : static_cast<std::uint16_t>(sum >> 24);
  return out;
}

// The paper's controller with the table encoder: the host configuration.
using table_paper_controller = controller<three_signal_table_encoder>;
template <>
// 1.5 KB of agent and table plus the 20 KB encoder table.
inline constexpr std::size_t controller_ram_budget<three_signal_table_encoder> = 1536 + 20 * 1024;
static_assert(fits_ram_budget<three_signal_table_encoder>(), "table paper controller over its RAM budget");

}  // namespace rprime::core
