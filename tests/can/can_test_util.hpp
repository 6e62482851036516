// Helpers for the CAN tests: the robot's frames for one cycle.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "rprime/can/messages.hpp"

namespace rprime::can::test {

struct cycle_data {
  std::uint8_t cycle = 0;
  std::array<std::uint16_t, 7> range_mm{1000, 1100, 1200, 1300, 1400, 1500, 1600};
  std::uint8_t valid_mask = 0x7F;
  bool bump_left = false;
  bool bump_right = false;
};

// sonar_a, sonar_b, sonar_c, bump of one cycle, in that order.
inline std::vector<hal::can_frame> cycle_frames(const cycle_data& c) {
  std::vector<hal::can_frame> out;
  for (std::uint8_t part = 0; part < sonar_frame_count; ++part) {
    sonar_msg m;
    m.part = part;
    m.cycle = c.cycle;
    for (std::uint8_t i = 0; i < m.count(); ++i) {
      const int disc = m.first_disc() + i;
      m.range_mm[i] = c.range_mm[static_cast<std::size_t>(disc)];
      if ((c.valid_mask >> disc) & 1) m.valid_bits = static_cast<std::uint8_t>(m.valid_bits | (1 << i));
    }
    out.push_back(encode(m).value());
  }
  bump_msg b;
  b.cycle = c.cycle;
  b.bump_left = c.bump_left;
  b.bump_right = c.bump_right;
  out.push_back(encode(b).value());
  return out;
}

inline std::vector<hal::can_frame> cycle_frames(std::uint8_t cycle) {
  cycle_data c;
  c.cycle = cycle;
  return cycle_frames(c);
}

}  // namespace rprime::can::test
