// Shared by the simulator fuzz targets and the CAN seed generator: a cheap
// world to drive in.
#pragma once

#include "rprime/sim/world.hpp"

namespace rprime::fuzz {

// Four walls around the rectangle (0, 0)..(width_mm, depth_mm), mm.
inline sim::world walled_room(const char* name, double width_mm, double depth_mm) {
  sim::world w;
  w.name = name;
  const sim::vec2 c[4] = {{0, 0}, {width_mm, 0}, {width_mm, depth_mm}, {0, depth_mm}};
  for (int i = 0; i < 4; ++i) (void)w.add_segment({c[i], c[(i + 1) % 4]});
  return w;
}

}  // namespace rprime::fuzz
