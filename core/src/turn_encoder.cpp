#include "rprime/core/turn_encoder.hpp"

namespace rprime::core {

std::uint8_t turn_memory_encoder::allowed(const encoded_state& e, std::uint8_t turn, bool recovering) {
  constexpr unsigned fwd = 1u << static_cast<unsigned>(action::forward);
  constexpr unsigned right = 1u << static_cast<unsigned>(action::spin_right);
  constexpr unsigned left = 1u << static_cast<unsigned>(action::spin_left);
  constexpr unsigned back = 1u << static_cast<unsigned>(action::backward);
  unsigned mask = fwd | right | left | back;
  const fuzzy_set l = e.set[0];
  const fuzzy_set f = e.set[1];
  const fuzzy_set r = e.set[2];
  if (f == fuzzy_set::nearest) mask &= ~fwd;
  if (!e.bump && (l == fuzzy_set::nearest || r == fuzzy_set::nearest) && f <= fuzzy_set::near) mask &= ~fwd;
  if (!e.bump) mask &= ~back;
  if (recovering && !e.bump) mask &= ~fwd;
  if (turn == 1) mask &= ~left;
  if (turn == 2) mask &= ~right;
  return static_cast<std::uint8_t>(mask);
}

shielded_state turn_memory_encoder::encode_shielded(const observation& obs) const {
  const encoded_state e = base_.encode(obs);
  shielded_state out;
  out.state = static_cast<std::uint16_t>(e.state * turn_values + turn_);
  out.phi = e.phi;
  out.bump = e.bump;
  out.allowed = allowed(e, turn_, recover_ > 0);
  return out;
}

}  // namespace rprime::core
