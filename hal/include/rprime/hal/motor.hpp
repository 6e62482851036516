// Motor interface: a body velocity, plus stop. The learner's actions are
// mapped to velocities in the control layer (control/action_profile.hpp).
#pragma once

#include <cstdint>

#include "rprime/core/status.hpp"

namespace rprime::hal {

// A body velocity command. Positive v drives forward; positive omega turns
// counter-clockwise (left) seen from above.
struct velocity {
  std::int16_t v_mm_s = 0;      // translational, mm/s
  std::int16_t omega_deg_s = 0; // rotational, deg/s
  // Field-wise equality.
  friend constexpr bool operator==(velocity, velocity) = default;
};

// The drive a backend implements (do_set_velocity, do_stop).
class motor {
 public:
  virtual ~motor() = default;

  // Commands a body velocity. Backends clamp to their robot's limits
  // (Pioneer 1: 400 mm/s, 100 deg/s) and document it.
  // Returns: ok; link_down when not connected (nothing is sent).
  core::status set_velocity(velocity cmd) { return do_set_velocity(cmd); }

  // Commands zero velocity. Always attempted, even when the link is believed
  // down (best effort). Returns the backend's status.
  core::status stop() { return do_stop(); }

 private:
  virtual core::status do_set_velocity(velocity cmd) = 0;
  virtual core::status do_stop() = 0;
};

}  // namespace rprime::hal
