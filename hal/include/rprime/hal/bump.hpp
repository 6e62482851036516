// Bump/stall interface. A Pioneer 1 has no bumper ring: its backends report
// the wheel stall bits here.
#pragma once

#include "rprime/core/status.hpp"

namespace rprime::hal {

// Contact on either side.
struct bump_state {
  bool left = false;   // left bumper or left wheel stalled
  bool right = false;  // right bumper or right wheel stalled
  // true on any contact.
  [[nodiscard]] constexpr bool any() const { return left || right; }
};

// The contact sensor a backend implements (do_read).
class bump {
 public:
  virtual ~bump() = default;
  // Current contact state; stays set while in contact. Non-blocking.
  // Returns: the state; link_down if the backend has lost its robot.
  [[nodiscard]] core::result<bump_state> read() { return do_read(); }

 private:
  virtual core::result<bump_state> do_read() = 0;
};

}  // namespace rprime::hal
