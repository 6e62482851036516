// The sonar model's parameters, and the override layers that set them.
//
// Effective parameters = sonar_model{} defaults, then the world file's
// [sonar] table, then the robot file's [sonar] table (an experiment sets
// fields of robot_config::sonar to override both). See docs/WORLDS.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rprime::sim {

// How simulated sonar discs see (worlds and robots may override fields).
struct sonar_model {
  double cone_half_angle_deg = 15.0;  // cone half-width, [0, 90)
  std::uint8_t rays = 5;              // rays per cone, 1..32, spread evenly over the cone
  std::uint16_t min_range_mm = 200;   // nearer echoes read as this, > 0
  std::uint16_t max_range_mm = 5000;  // no echo within it: reads this, valid = false
  double noise_fraction = 0.01;       // Gaussian sigma = fraction x true range, [0, 1]
  bool specular = false;              // rays hitting beyond specular_angle_deg get no echo
  double specular_angle_deg = 22.5;   // incidence from the normal, (0, 90]
  double dropout = 0.0;               // per-reading probability of no echo, [0, 1]
  // Fault models, all off by default (docs/WORLDS.md, "Sonar faults"). They
  // draw from their own random stream, so enabling them leaves the noise
  // and dropout draws unchanged.
  double stuck = 0.0;                 // per-reading probability that the disc sticks, [0, 1]
  std::uint32_t stuck_ms = 2000;      // a stuck disc repeats its reading this long, 1..600000 ms
  double zero_reading = 0.0;          // per-reading probability of a valid 0 mm reading, [0, 1]
  double all_max = 0.0;               // per-scan probability that every disc reads max_range_mm, valid, [0, 1]
};

// Returns: "" if `m` is usable, otherwise what is wrong (names the field).
std::string validate(const sonar_model& m);

// A partial set of sonar parameters: each engaged field replaces the one
// below it.
struct sonar_overrides {
  std::optional<double> cone_half_angle_deg;  // replaces sonar_model::cone_half_angle_deg
  std::optional<std::uint8_t> rays;  // replaces sonar_model::rays
  std::optional<std::uint16_t> min_range_mm;  // replaces sonar_model::min_range_mm
  std::optional<std::uint16_t> max_range_mm;  // replaces sonar_model::max_range_mm
  std::optional<double> noise_fraction;  // replaces sonar_model::noise_fraction
  std::optional<bool> specular;  // replaces sonar_model::specular
  std::optional<double> specular_angle_deg;  // replaces sonar_model::specular_angle_deg
  std::optional<double> dropout;  // replaces sonar_model::dropout
  std::optional<double> stuck;  // replaces sonar_model::stuck
  std::optional<std::uint32_t> stuck_ms;  // replaces sonar_model::stuck_ms
  std::optional<double> zero_reading;  // replaces sonar_model::zero_reading
  std::optional<double> all_max;  // replaces sonar_model::all_max

  // Writes every engaged field into `m`.
  void apply_to(sonar_model& m) const;
};

}  // namespace rprime::sim
