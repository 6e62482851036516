// The simulated robot: body, speed limits, control period, action
// velocities and sonar poses. robot_config{} is a Pioneer 1 (facts:
// shared psos-protocol.md section 5); sim/robots/pioneer1.toml says the same.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rprime/control/action_profile.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/sim/sonar_model.hpp"

namespace rprime::sim {

// One sonar disc, in the robot frame: x forward, y left (mm); heading CCW+
// from the robot's forward axis (degrees).
struct sonar_pose {
  double x_mm = 0.0;  // forward
  double y_mm = 0.0;  // left
  double theta_deg = 0.0;  // CCW from forward
};

// Most discs a robot file may declare.
inline constexpr std::size_t max_sonars = 16;

// A robot model: body, limits, actions and sonar ring (robot files).
struct robot_config {
  std::string name = "pioneer1";  // for logs
  double radius_mm = 220.0;            // body circle, > 0
  std::int16_t max_speed_mm_s = 400;   // |v| limit, > 0
  std::int16_t max_turn_deg_s = 100;   // |omega| limit, > 0
  double wheel_offset_mm = 300.0;      // wheel speeds R,L = v +/- omega[rad/s] x this (ARIA DiffConv 1/300)
  hal::millis control_period_ms = 100; // one control step (the Pioneer SIP cycle), > 0
  control::action_profile actions{};   // forward 250, back -150 mm/s, spins +/-60 deg/s
  // Discs 0..6 of a Pioneer 1: left, front (30, 15, 0, -15, -30 deg), right.
  std::vector<sonar_pose> sonars{
      {100, 100, 90}, {120, 80, 30}, {130, 40, 15}, {130, 0, 0},
      {130, -40, -15}, {120, -80, -30}, {100, -100, -90}};
  sonar_overrides sonar;  // layered over the world's [sonar] (sonar_model.hpp)
};

// Returns: "" if `r` is usable, otherwise what is wrong (names the field):
// radius/limits/period positive, 1..max_sonars discs inside the body
// circle, action velocities within the limits.
std::string validate(const robot_config& r);

// `v` clamped to the robot's limits (|v| <= max_speed, |omega| <= max_turn).
hal::velocity clamp(const robot_config& r, hal::velocity v);

}  // namespace rprime::sim
