// A CAN robot (rprime-sim --can, or a robot speaking hal/can/rprime.dbc) as
// a robot_link, on a SocketCAN interface (--can IFACE). next_period() waits
// for the next complete sensor set (the robot's 100 ms cycle, or faster
// from an accelerated / lock-step simulator). After a link loss (no sensor
// set for 300 ms: the backend has already sent the stop) it waits up to
// reconnect_s for the robot to come back before giving up with link_down.
// Link events and error counters go to stderr.
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"
#include "rprime/posix/result.hpp"

namespace rprime::host {

// Timing of a CAN robot link.
struct can_link_options {
  double connect_timeout_s = 5.0;  // for the first sensor set
  double reconnect_s = 10.0;       // after a link loss
  double stats_every_s = 10.0;     // periodic status line (0 = only on changes and at close)
};

// The connected link, or an error (e.g. "vcan0: no such CAN interface",
// "this kernel has no CAN support ...", or no robot publishing).
posix::result<std::unique_ptr<experiment::robot_link>> open_can_link(const experiment::link_options& o, const can_link_options& co = {});

}  // namespace rprime::host
