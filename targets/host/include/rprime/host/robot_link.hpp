// open_robot_link(): the one place that knows every backend (the
// simulator, PSOS over serial or TCP, CAN), behind rprime::host::robot_link.
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"

namespace rprime::host {

// Opens the robot `o` selects. Returns nullptr and sets `error` to a
// message naming what is wrong (unknown world, bad file with line number,
// a backend not built in) on failure.
std::unique_ptr<robot_link> open_robot_link(const link_options& o, std::string& error);

}  // namespace rprime::host
