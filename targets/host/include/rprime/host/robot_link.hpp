// open_robot_link(): the one place that knows every backend (the
// simulator, PSOS over serial or TCP, CAN), behind rprime::experiment::robot_link.
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"
#include "rprime/posix/result.hpp"

namespace rprime::host {

// Opens the robot `o` selects, or fails with a message naming what is wrong
// (unknown world, bad file with line number, a backend not built in).
posix::result<std::unique_ptr<experiment::robot_link>> open_robot_link(const experiment::link_options& o);

}  // namespace rprime::host
