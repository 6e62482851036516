// The rover rprime::core::panic() stops before aborting (src/panic.cpp).
#pragma once

#include "my_robot/rover.hpp"

namespace my_robot {
extern rover* panic_rover;  // set once at start-up, before the loop runs
}
