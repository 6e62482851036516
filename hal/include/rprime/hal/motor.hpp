// Motor interface: a discrete action, or a velocity pair, plus stop.
#pragma once

#include <cstdint>

#include "rprime/core/action.hpp"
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

// How each discrete action maps to a velocity held for one control period.
// Defaults are the rprime simulator's (and the paper's prototype's).
struct action_profile {
  velocity forward{250, 0};  // action::forward
  velocity spin_right{0, -60};  // action::spin_right (clockwise)
  velocity spin_left{0, 60};  // action::spin_left (counter-clockwise)
  velocity backward{-150, 0};  // action::backward

  // The velocity of action `a`.
  [[nodiscard]] constexpr velocity of(core::action a) const {
    switch (a) {
      case core::action::forward: return forward;
      case core::action::spin_right: return spin_right;
      case core::action::spin_left: return spin_left;
      case core::action::backward: return backward;
    }
    return {};
  }
};

// The drive a backend implements (do_set_velocity, do_stop).
class motor {
 public:
  virtual ~motor() = default;

  // Drives with the profile's velocity for `a` until the next command.
  // Returns: ok; link_down when the robot is not connected (nothing is sent).
  core::status drive(core::action a) { return set_velocity(profile_.of(a)); }

  // Commands a body velocity. Backends clamp to their robot's limits
  // (Pioneer 1: 400 mm/s, 100 deg/s) and document it.
  // Returns: ok; link_down when not connected (nothing is sent).
  core::status set_velocity(velocity cmd) { return do_set_velocity(cmd); }

  // Commands zero velocity. Always attempted, even when the link is believed
  // down (best effort). Returns the backend's status.
  core::status stop() { return do_stop(); }

  // Sets the velocities drive() uses from the next call.
  void set_profile(const action_profile& p) { profile_ = p; }
  // The velocities drive() uses.
  [[nodiscard]] const action_profile& profile() const { return profile_; }

 private:
  virtual core::status do_set_velocity(velocity cmd) = 0;
  virtual core::status do_stop() = 0;

  action_profile profile_{};
};

}  // namespace rprime::hal
