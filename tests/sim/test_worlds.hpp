// Small worlds built in code for the sim tests.
#pragma once

#include "rprime/sim/simulator.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::sim::testing {

// A closed square room [0, side] x [0, side] mm, walls only.
inline world square_room(double side) {
  world w;
  w.name = "square";
  const vec2 c[4] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  for (int i = 0; i < 4; ++i) (void)w.add_segment({c[i], c[(i + 1) % 4]});
  return w;
}

// A robot config with a noise-free, dropout-free sonar.
inline robot_config quiet_robot() {
  robot_config r;
  r.sonar.noise_fraction = 0.0;
  r.sonar.dropout = 0.0;
  return r;
}

}  // namespace rprime::sim::testing
