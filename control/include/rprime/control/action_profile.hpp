// The learner's discrete actions as body velocities: the control layer's
// half of a motor command. The HAL motor drives velocities only
// (hal::motor::set_velocity); control::loop maps each action through an
// action_profile before it commands the motor.
#pragma once

#include "rprime/core/action.hpp"
#include "rprime/hal/motor.hpp"

namespace rprime::control {

// How each discrete action maps to a velocity held for one control period.
// Defaults are the rprime simulator's (and the paper's prototype's).
struct action_profile {
  hal::velocity forward{250, 0};     // action::forward, mm/s
  hal::velocity spin_right{0, -60};  // action::spin_right (clockwise), deg/s
  hal::velocity spin_left{0, 60};    // action::spin_left (counter-clockwise), deg/s
  hal::velocity backward{-150, 0};   // action::backward, mm/s

  // The velocity of action `a` (zero for a value outside the enum).
  [[nodiscard]] constexpr hal::velocity of(core::action a) const {
    switch (a) {
      case core::action::forward: return forward;
      case core::action::spin_right: return spin_right;
      case core::action::spin_left: return spin_left;
      case core::action::backward: return backward;
    }
    return {};
  }
  // Field-wise equality.
  friend constexpr bool operator==(const action_profile&, const action_profile&) = default;
};

}  // namespace rprime::control
