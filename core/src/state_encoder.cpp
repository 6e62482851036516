#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

namespace {
constexpr bool valid_bit(const observation& obs, unsigned disc) { return ((obs.valid_mask >> disc) & 1u) != 0; }
}  // namespace

encoded_state three_signal_encoder::encode(const observation& obs) const {
  encoded_state out{};
  out.signal_count = signal_count;

  // Front: the nearest valid reading among discs 1..5.
  bool front_valid = false;
  std::uint16_t front_mm = 0;
  for (unsigned d = 1; d <= 5; ++d) {
    if (!valid_bit(obs, d)) continue;
    if (!front_valid || obs.range_mm[d] < front_mm) front_mm = obs.range_mm[d];
    front_valid = true;
  }
  const membership m[3] = {fuzzy_.classify(obs.range_mm[0], valid_bit(obs, 0)),
                           fuzzy_.classify(front_mm, front_valid),
                           fuzzy_.classify(obs.range_mm[6], valid_bit(obs, 6))};
  std::uint32_t sum = 0;
  for (int i = 0; i < 3; ++i) {
    out.set[i] = m[i].set;
    out.degree[i] = m[i].degree;
    sum += static_cast<std::uint32_t>(m[i].degree.raw);
  }
  out.phi = mean_of<3>(sum);
  out.bump = obs.bump;
  out.state = obs.bump ? bump_state : state_of(m[0].set, m[1].set, m[2].set);
  return out;
}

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

}  // namespace rprime::core
