// State encoders: a sonar observation -> a discrete state + the certainty φ,
// or a fuzzy state (the weighted neighbour states the interpolating
// controller learns on).
//
// Every encoder models the state_encoder concept below, which
// controller<Encoder> and fuzzy_controller<Encoder> check with
// static_assert: state_count, bump_state, signal_count, id, encode(),
// encode_state(), neighbours(), fuzzy() and configure().
//
// Reading rules (both encoders):
//   - a disc whose valid_mask bit is 0 (invalid, stale, no echo) counts as
//     farthest with degree 1; the control loop clears the bit for readings
//     older than its max age;
//   - a valid 0 mm reading is below 200 mm: nearest, degree 1;
//   - φ = the mean of the signals' winning degrees, rounded to nearest;
//     exactly 1 (q16::one()) when every signal has degree 1, >= 0.5 always;
//   - with a bump the state is bump_state, whatever the ranges; φ and the
//     per-signal classes are still computed from the ranges.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "rprime/core/action.hpp"
#include "rprime/core/fixed.hpp"
#include "rprime/core/fuzzy.hpp"

namespace rprime::core {

// Most fuzzy signals an encoder may have.
inline constexpr std::uint8_t max_signals = 7;

// An observation as the agent sees it: state number, certainty φ, signals.
struct encoded_state {
  std::uint16_t state = 0;   // 0 .. Encoder::state_count - 1
  q16 phi = q16::one();      // certainty, [0.5, 1]
  bool bump = false;         // state == bump_state
  std::uint8_t signal_count = 0;  // signals used in set[] and degree[]
  fuzzy_set set[max_signals]{};  // winning set per signal (first signal_count used)
  q16 degree[max_signals]{};     // its degree
};

// What the agent reads of an encoded observation: encoded_state's state,
// phi and bump (Encoder::encode_state).
struct state_phi {
  std::uint16_t state = 0;  // 0 .. Encoder::state_count - 1
  q16 phi = q16::one();     // certainty, [0.5, 1]
  bool bump = false;        // state == bump_state
};

// One discrete state of a fuzzy (interpolated) state and its joint
// membership; the weights of a fuzzy state sum to exactly q16::one().
struct fuzzy_neighbour {
  std::uint16_t state = 0;  // table row
  q16 weight{};             // joint membership, (0, 1]
};

// The fuzzy state of n signals from their per-signal degrees sig[0, n)
// (each summing to one; n <= max_signals): the up to 2^n discrete states
// formed from every combination of the signals' sets, weighted by the
// product of their degrees, written to out[0, count) (out holds 2^n) in
// enumeration order, signal 0 the most significant digit of
// sum(set_i << 2(n−1−i)), a signal with two sets contributing its lower set
// first. Weights are rounded to q16 and the residue goes to the first
// heaviest, so they sum to exactly one; zero weights are dropped. keep = K
// > 0 keeps the K heaviest (ties: enumeration order), heaviest first,
// renormalised. Returns the count, >= 1. An encoder's neighbours() calls it.
std::uint8_t expand_neighbours(const set_degrees* sig, std::uint8_t n, std::uint8_t keep, fuzzy_neighbour* out);

// What controller<E> and fuzzy_controller<E> need of a state encoder E:
//   E::state_count, E::bump_state  table rows and the collision state
//   E::signal_count                fuzzy signals per state (<= max_signals)
//   E::id                          stored in policy images (pick an unused one)
//   e.encode(obs)                  -> encoded_state (state, φ, per-signal sets)
//   e.encode_state(obs)            -> state_phi (encode's state, φ, bump)
//   e.neighbours(obs, keep, out)   -> count: the fuzzy state of obs in
//                                     out[0, count) (out holds
//                                     2^signal_count; see expand_neighbours;
//                                     a bump is bump_state with weight 1)
//   e.fuzzy()                      -> const fuzzy_encoder& (saved in images)
//   e.configure(bands)             -> status (ok, or invalid_argument and unchanged)
template <class E>
concept state_encoder = requires(const E& e, E& m, const observation& obs, const band_config& bands,
                                 std::uint8_t keep, fuzzy_neighbour* out) {
  requires std::is_same_v<decltype(E::state_count), const std::uint16_t>;
  requires std::is_same_v<decltype(E::bump_state), const std::uint16_t>;
  requires std::is_same_v<decltype(E::signal_count), const std::uint8_t>;
  requires std::is_same_v<decltype(E::id), const std::uint8_t>;
  requires E::signal_count >= 1 && E::signal_count <= max_signals;
  requires E::bump_state < E::state_count;
  { e.encode(obs) } -> std::same_as<encoded_state>;
  { e.encode_state(obs) } -> std::same_as<state_phi>;
  { e.neighbours(obs, keep, out) } -> std::same_as<std::uint8_t>;
  { e.fuzzy() } -> std::same_as<const fuzzy_encoder&>;
  { m.configure(bands) } -> std::same_as<status>;
};

// Mean of N q16 degrees whose raw sum is `sum`, rounded to nearest,
// without division: floor((sum + N/2) / N) by multiply-shift.
// Exact for sum <= 8 * 65536 (checked exhaustively in tests).
template <std::uint32_t N>
constexpr q16 mean_of(std::uint32_t sum) {
  static_assert(N >= 1 && N <= 8);
  constexpr int shift = 35;
  constexpr std::uint64_t magic = ((std::uint64_t{1} << shift) + N - 1) / N;  // ceil(2^35 / N)
  const std::uint64_t x = std::uint64_t{sum} + N / 2;
  return q16::from_raw(static_cast<std::int32_t>((x * magic) >> shift));
}

// The paper's encoder: left = disc 0, front = min(discs 1..5) over the valid
// ones (all five invalid: farthest), right = disc 6. Without a bump the
// state is (L<<4)|(F<<2)|R with L, F, R the fuzzy_set values (0..63); with a
// bump it is 64. 65 states.
class three_signal_encoder {
 public:
  static constexpr std::uint16_t state_count = 65;  // table rows
  static constexpr std::uint16_t bump_state = 64;  // the collision state
  static constexpr std::uint8_t signal_count = 3;  // left, front, right
  static constexpr std::uint8_t id = 1;  // encoder id in policy images

  constexpr three_signal_encoder() = default;
  // With the bands of `f`.
  explicit constexpr three_signal_encoder(const fuzzy_encoder& f) : fuzzy_(f) {}

  // Returns: ok; invalid_argument (encoder unchanged).
  status configure(const band_config& c) { return fuzzy_.configure(c); }
  // The fuzzy encoder in use.
  [[nodiscard]] const fuzzy_encoder& fuzzy() const { return fuzzy_; }

  // Pure, integer-only, ISR-safe. Always inlined.
  [[nodiscard, gnu::always_inline]] encoded_state encode(const observation& obs) const;
  // encode(obs) without the per-signal sets and degrees: what the agent
  // reads, for the controller step. Pure, integer-only, ISR-safe, inlined.
  [[nodiscard, gnu::always_inline]] state_phi encode_state(const observation& obs) const;
  // The fuzzy state of obs (state_encoder): count 1..8 in out[0, 8).
  // keep: 0 (all) or the K heaviest. Pure, integer-only.
  std::uint8_t neighbours(const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) const;

  // The encoded_state of three packed signal words (left: set << 28 |
  // degree, front: set << 26 | degree, right: set << 24 | degree; the
  // fields do not overlap, so their sum is (L<<4 | F<<2 | R) << 24 plus the
  // degree sum) with φ already taken from that degree sum. The layout
  // three_signal_table_encoder's masked table words share. Pure, inlined.
  [[nodiscard, gnu::always_inline]] static encoded_state unpack(std::uint32_t left, std::uint32_t front,
                                                                std::uint32_t right, q16 phi, bool bump);

  // The three signals' readings of `obs`, mm: left = disc 0, front = the
  // minimum of discs 1..5, right = disc 6, an invalid disc read as 0xFFFF
  // (farthest, degree 1; see fuzzy_encoder::classify_reading), so the front
  // is the nearest valid disc, or 0xFFFF when none is. Pure, inlined.
  struct signal_readings {
    std::uint16_t left = 0;   // disc 0, mm (0xFFFF: invalid)
    std::uint16_t front = 0;  // min of discs 1..5, mm (0xFFFF: none valid)
    std::uint16_t right = 0;  // disc 6, mm (0xFFFF: invalid)
  };
  [[nodiscard, gnu::always_inline]] static signal_readings readings(const observation& obs);

  // The state of a class triple without bump.
  static constexpr std::uint16_t state_of(fuzzy_set l, fuzzy_set f, fuzzy_set r) {
    return static_cast<std::uint16_t>((static_cast<unsigned>(l) << 4) |
                                      (static_cast<unsigned>(f) << 2) | static_cast<unsigned>(r));
  }

 private:
  struct packed_signals {
    std::uint32_t left, front, right;  // classify_packed<28>, <26>, <24>
  };
  [[gnu::always_inline]] packed_signals classify(const observation& obs) const;
  static constexpr q16 phi_of(std::uint32_t degree_sum);

  fuzzy_encoder fuzzy_{};
};

inline three_signal_encoder::signal_readings three_signal_encoder::readings(const observation& obs) {
  const std::uint16_t* v = obs.range_mm;  // the usual case: every disc valid
  std::uint16_t masked[sonar_count];
  if ((obs.valid_mask & 0x7Fu) != 0x7Fu) {  // ((bit - 1) & 0xFFFF) is 0 (valid) or 0xFFFF
    const unsigned valid = obs.valid_mask;
    for (unsigned d = 0; d < sonar_count; ++d) {
      masked[d] = static_cast<std::uint16_t>(obs.range_mm[d] | ((((valid >> d) & 1u) - 1u) & 0xFFFFu));
    }
    v = masked;
  }
  // cppcheck-suppress uninitvar ; v is masked only after the loop above filled every element
  std::uint16_t front = v[1];
  for (unsigned d = 2; d <= 5; ++d) front = v[d] < front ? v[d] : front;
  return {v[0], front, v[6]};
}

// The three signals of `obs` as classify_packed words, at the shifts that
// make their sum (set_l << 28 | set_f << 26 | set_r << 24) + degree sum.
inline three_signal_encoder::packed_signals three_signal_encoder::classify(const observation& obs) const {
  const signal_readings m = readings(obs);
  return {fuzzy_.classify_packed<28>(m.left), fuzzy_.classify_packed<26>(m.front), fuzzy_.classify_packed<24>(m.right)};
}

// φ = mean_of<3>(sum) = floor((sum + 1) / 3) of the three winning degrees'
// raw sum. Every winning degree is 2^15 + r_i with 0 <= r_i <= 2^15, so
// y = sum + 1 - 3 * 2^15 is in [1, 98305] and floor((sum + 1) / 3) =
// 2^15 + floor(y / 3), where floor(y / 3) = (y * 43691) >> 17 for y < 2^17
// and (y * 43691) >> 17 = (y * 21845 + (y >> 1)) >> 16 with y * 21845 +
// (y >> 1) < 2^31: 32-bit only (checked against mean_of<3> over every sum).
constexpr q16 three_signal_encoder::phi_of(std::uint32_t degree_sum) {
  const std::uint32_t y = degree_sum - (3u << 15) + 1u;
  return q16::from_raw(static_cast<std::int32_t>((1u << 15) + ((y * 21845u + (y >> 1)) >> 16)));
}

inline state_phi three_signal_encoder::encode_state(const observation& obs) const {
  const packed_signals p = classify(obs);
  const std::uint32_t sum = p.left + p.front + p.right;  // the fields do not overlap (see classify)
  const auto state = static_cast<std::uint16_t>(sum >> 24);
  return {obs.bump ? bump_state : state, phi_of(sum & 0xFFFFFFu), obs.bump};
}

inline encoded_state three_signal_encoder::unpack(std::uint32_t left, std::uint32_t front, std::uint32_t right,
                                                  q16 phi, bool bump) {
  constexpr std::uint32_t degree_mask = 0x1FFFFu;  // a packed word's degree
  encoded_state out{};
  out.signal_count = signal_count;
  out.set[0] = static_cast<fuzzy_set>(left >> 28);
  out.set[1] = static_cast<fuzzy_set>(front >> 26);
  out.set[2] = static_cast<fuzzy_set>(right >> 24);
  out.degree[0] = q16::from_raw(static_cast<std::int32_t>(left & degree_mask));
  out.degree[1] = q16::from_raw(static_cast<std::int32_t>(front & degree_mask));
  out.degree[2] = q16::from_raw(static_cast<std::int32_t>(right & degree_mask));
  out.phi = phi;
  out.bump = bump;
  out.state = bump ? bump_state : static_cast<std::uint16_t>((left + front + right) >> 24);
  return out;
}

inline encoded_state three_signal_encoder::encode(const observation& obs) const {
  const packed_signals p = classify(obs);
  return unpack(p.left, p.front, p.right, phi_of((p.left + p.front + p.right) & 0xFFFFFFu), obs.bump);
}

// The paper's future work: all seven discs independent. Without a bump the
// state is sum(set_i << 2*(6-i)) (disc 0 in the top bits, 0..16383); with a
// bump it is 16384. 4^7 + 1 = 16385 states: a 65,540-entry table (256 KiB
// at 4 bytes per value), for hosts and large targets only.
class seven_signal_encoder {
 public:
  static constexpr std::uint16_t state_count = 16385;  // table rows
  static constexpr std::uint16_t bump_state = 16384;  // the collision state
  static constexpr std::uint8_t signal_count = 7;  // one per disc
  static constexpr std::uint8_t id = 2;  // encoder id in policy images

  constexpr seven_signal_encoder() = default;
  // With the bands of `f`.
  explicit constexpr seven_signal_encoder(const fuzzy_encoder& f) : fuzzy_(f) {}

  // Returns: ok; invalid_argument (encoder unchanged).
  status configure(const band_config& c) { return fuzzy_.configure(c); }
  // The fuzzy encoder in use.
  [[nodiscard]] const fuzzy_encoder& fuzzy() const { return fuzzy_; }

  // Pure, integer-only, ISR-safe.
  [[nodiscard]] encoded_state encode(const observation& obs) const;
  // encode(obs)'s state, phi and bump.
  [[nodiscard]] state_phi encode_state(const observation& obs) const {
    const encoded_state e = encode(obs);
    return {e.state, e.phi, e.bump};
  }
  // The fuzzy state of obs (state_encoder): count 1..128 in out[0, 128).
  std::uint8_t neighbours(const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) const;

 private:
  fuzzy_encoder fuzzy_{};
};

}  // namespace rprime::core

namespace rprime::core {
static_assert(state_encoder<three_signal_encoder>);
static_assert(state_encoder<seven_signal_encoder>);
}  // namespace rprime::core
