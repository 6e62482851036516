// A PSOS robot (a real Pioneer 1, or rprime-sim) as a robot_link: on a
// serial device (--serial DEV [--baud N]) or at TCP HOST:PORT (--tcp).
// next_period() waits for the next SIP (the robot's 100 ms cycle, or
// faster from an accelerated simulator). While the link is lost it keeps
// reconnecting for up to reconnect_s before giving up with link_down.
// The link state, SIP rate and error counters go to stderr.
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"
#include "rprime/posix/result.hpp"

namespace rprime::host {

// Timing of a PSOS robot link.
struct psos_link_options {
  double connect_timeout_s = 5.0;   // first connection
  double reconnect_s = 10.0;        // after a link loss
  double stats_every_s = 10.0;      // periodic status line (0 = only on changes and at close)
};

// The connected link, or an error naming the device/endpoint and why.
posix::result<std::unique_ptr<experiment::robot_link>> open_psos_link(const experiment::link_options& o, const psos_link_options& po = {});

}  // namespace rprime::host
