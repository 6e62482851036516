// The robot's discrete actions and the sensor observation the core consumes.
#pragma once

#include <cstdint>

namespace rprime::core {

// The paper's four actions. The numeric values are part of the policy image
// and CAN formats: never reorder.
enum class action : std::uint8_t {
  forward = 0,
  spin_right = 1,  // clockwise seen from above (negative omega)
  spin_left = 2,   // counter-clockwise (positive omega)
  backward = 3,
};
// Number of actions (the table's columns).
inline constexpr std::uint8_t action_count = 4;

// Name of an action, for logs and files. Never returns nullptr.
constexpr const char* to_string(action a) {
  switch (a) {
    case action::forward: return "forward";
    case action::spin_right: return "spin_right";
    case action::spin_left: return "spin_left";
    case action::backward: return "backward";
  }
  return "?";
}

// Number of sonar discs on a Pioneer 1: 0 = left (+90 deg), 1..5 = front
// (+30..-30 deg), 6 = right (-90 deg).
inline constexpr std::uint8_t sonar_count = 7;

// One control period's sensor input, as the controller sees it.
// range_mm[i] is disc i's range in mm (any value; the encoder clamps to
// 200..5000). A disc whose bit in valid_mask is 0 (no echo, stale or failed)
// is treated as "farthest" by the encoder.
struct observation {
  std::uint16_t range_mm[sonar_count]{};  // disc i's range, mm (see above)
  std::uint8_t valid_mask = 0;  // bit i set: range_mm[i] is a fresh, valid reading
  bool bump = false;            // contact/stall this period
};

}  // namespace rprime::core
