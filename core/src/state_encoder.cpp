#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

namespace {
constexpr bool valid_bit(const observation& obs, unsigned disc) { return ((obs.valid_mask >> disc) & 1u) != 0; }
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

}  // namespace rprime::core
