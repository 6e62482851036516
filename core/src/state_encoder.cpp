#include "rprime/core/state_encoder.hpp"

#include "agent_math.hpp"

namespace rprime::core {

namespace {
constexpr bool valid_bit(const observation& obs, unsigned disc) { return ((obs.valid_mask >> disc) & 1u) != 0; }

// Q30 weight of "one".
constexpr std::int32_t w30_one = std::int32_t{1} << 30;

// Moves the weights (Q30 in weight.raw) to q16 summing to exactly one:
// round each, give the residue to the first heaviest, drop zeros.
std::uint8_t finish_weights(fuzzy_neighbour* out, std::uint8_t count, std::uint64_t inv) {
  std::int32_t sum = 0;
  std::uint8_t heaviest = 0;
  for (std::uint8_t j = 1; j < count; ++j) {
    if (out[j].weight.raw > out[heaviest].weight.raw) heaviest = j;
  }
  for (std::uint8_t j = 0; j < count; ++j) {
    const std::uint64_t w30 = static_cast<std::uint32_t>(out[j].weight.raw);
    // inv = 2^46 / S (renormalising) or 0 (weights already sum to 2^30).
    const auto w16 = inv == 0 ? static_cast<std::int32_t>((w30 + (1u << 13)) >> 14)
                              : static_cast<std::int32_t>((w30 * inv + (std::uint64_t{1} << 29)) >> 30);
    out[j].weight = q16::from_raw(w16);
    sum += w16;
  }
  out[heaviest].weight = q16::from_raw(out[heaviest].weight.raw + (q16::one_raw - sum));
  std::uint8_t kept = 0;
  for (std::uint8_t j = 0; j < count; ++j) {
    if (out[j].weight.raw > 0) out[kept++] = out[j];
  }
  return kept;
}

}  // namespace

encoded_state seven_signal_encoder::encode(const observation& obs) const {
  encoded_state out{};
  out.signal_count = signal_count;
  std::uint32_t sum = 0;
  unsigned state = 0;
  for (unsigned d = 0; d < sonar_count; ++d) {
    const membership m = fuzzy_.classify(obs.range_mm[d], valid_bit(obs, d));
    out.set[d] = m.set;
    out.degree[d] = m.degree;
    sum += static_cast<std::uint32_t>(m.degree.raw);
    state = (state << 2) | static_cast<unsigned>(m.set);
  }
  out.phi = mean_of<7>(sum);
  out.bump = obs.bump;
  out.state = obs.bump ? bump_state : static_cast<std::uint16_t>(state);
  return out;
}

std::uint8_t expand_neighbours(const set_degrees* sig, std::uint8_t n, std::uint8_t keep,
                                       fuzzy_neighbour* out) {
  out[0] = fuzzy_neighbour{0, q16::from_raw(w30_one)};
  std::uint8_t count = 1;
  for (std::uint8_t i = 0; i < n; ++i) {
    const unsigned shift = 2u * static_cast<unsigned>(n - 1 - i);
    std::uint8_t lo = fuzzy_set_count;
    std::uint8_t hi = fuzzy_set_count;
    for (std::uint8_t s = 0; s < fuzzy_set_count; ++s) {
      if (sig[i].degree[s].raw <= 0) continue;
      if (lo == fuzzy_set_count) {
        lo = s;
      } else {
        hi = s;
      }
    }
    if (lo == fuzzy_set_count) lo = fuzzy_set_count - 1;  // no degree at all: farthest (cannot happen)
    if (hi == fuzzy_set_count) {
      for (std::uint8_t j = 0; j < count; ++j) out[j].state = static_cast<std::uint16_t>(out[j].state | (lo << shift));
      continue;
    }
    const auto dl = static_cast<std::uint64_t>(sig[i].degree[lo].raw);
    const auto dh = static_cast<std::uint64_t>(sig[i].degree[hi].raw);
    for (std::uint8_t j = 0; j < count; ++j) {
      const auto w = static_cast<std::uint64_t>(out[j].weight.raw);  // Q30, <= 2^30
      out[count + j].state = static_cast<std::uint16_t>(out[j].state | (hi << shift));
      out[count + j].weight = q16::from_raw(static_cast<std::int32_t>((w * dh + (1u << 15)) >> 16));
      out[j].state = static_cast<std::uint16_t>(out[j].state | (lo << shift));
      out[j].weight = q16::from_raw(static_cast<std::int32_t>((w * dl + (1u << 15)) >> 16));
    }
    count = static_cast<std::uint8_t>(count * 2u);
  }
  if (keep == 0 || keep >= count) return finish_weights(out, count, 0);
  // Top-K in place: out[0, keep) sorted by weight, descending; an equal
  // weight never displaces an earlier one (ties: enumeration order). Then
  // renormalise.
  for (std::uint8_t j = 1; j < count; ++j) {
    // Before K are kept: insertion sort. After: replace the lightest kept.
    std::uint8_t p = j < keep ? j : static_cast<std::uint8_t>(keep - 1);
    if (j >= keep && out[j].weight.raw <= out[p].weight.raw) continue;
    const fuzzy_neighbour t = out[j];
    while (p > 0 && out[p - 1].weight.raw < t.weight.raw) {
      out[p] = out[p - 1];
      --p;
    }
    out[p] = t;
  }
  std::uint64_t total = 0;
  for (std::uint8_t k = 0; k < keep; ++k) total += static_cast<std::uint32_t>(out[k].weight.raw);
  if (total == 0) total = 1;  // every kept weight rounded to 0: finish_weights gives the residue
  return finish_weights(out, keep, detail::udiv64(std::uint64_t{1} << 46, total));
}

std::uint8_t three_signal_encoder::neighbours(const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) const {
  if (obs.bump) {
    out[0] = fuzzy_neighbour{three_signal_encoder::bump_state, q16::one()};
    return 1;
  }
  std::uint16_t front = 0xFFFF;  // the nearest valid disc of 1..5; none: farthest
  for (unsigned d = 1; d <= 5; ++d) {
    if (valid_bit(obs, d) && obs.range_mm[d] < front) front = obs.range_mm[d];
  }
  const set_degrees sig[3] = {fuzzy_.degrees(obs.range_mm[0], valid_bit(obs, 0)),
                              fuzzy_.degrees(front, front != 0xFFFF),
                              fuzzy_.degrees(obs.range_mm[6], valid_bit(obs, 6))};
  return expand_neighbours(sig, 3, keep, out);
}

std::uint8_t seven_signal_encoder::neighbours(const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) const {
  if (obs.bump) {
    out[0] = fuzzy_neighbour{seven_signal_encoder::bump_state, q16::one()};
    return 1;
  }
  set_degrees sig[sonar_count];
  for (unsigned d = 0; d < sonar_count; ++d) sig[d] = fuzzy_.degrees(obs.range_mm[d], valid_bit(obs, d));
  return expand_neighbours(sig, sonar_count, keep, out);
}

}  // namespace rprime::core
