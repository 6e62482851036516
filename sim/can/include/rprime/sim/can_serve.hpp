// Serves a simulator as a CAN robot on a SocketCAN interface until asked to
// stop: what `rprime-sim --can IFACE` runs. Linux only (rprime_socketcan).
#pragma once

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>

#include "rprime/posix/result.hpp"
#include "rprime/sim/can_robot.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::sim {

// What serve_can() serves, where, and for how long.
struct can_serve_options {
  std::string iface = "vcan0";  // SocketCAN interface
  can_robot_config robot{};     // pacing, period, watchdog
  std::uint64_t max_cycles = 0;  // stop after this many published cycles; 0 = until stop_flag
  std::uint32_t duration_ms = 0;  // stop after this much wall time; 0 = until stop_flag
  // "" = none. Otherwise a CSV file, one row per published cycle:
  // cycle,wall_ms,sim_ms,x_mm,y_mm,theta_rad,range0..range6,valid_mask,bump,state
  // (cycle is the 8-bit counter on the bus; ranges exactly as sent).
  std::string trace_csv;
  std::FILE* log = stderr;       // one line at start, on errors, and a summary; nullptr = silent
};

// Opens o.iface, publishes and serves until *stop_flag is non-zero (e.g.
// set by SIGINT/SIGTERM), max_cycles cycles went out or duration_ms passed, then sends a last
// status and closes. Interface down/up and bus errors are logged, counted
// and ridden out (the robot keeps its watchdog running).
// Returns success on a clean stop; an error when the interface cannot be
// opened or the trace file cannot be written (e.g. "vcan0: no such CAN
// interface").
posix::result<void> serve_can(simulator& sim, const can_serve_options& o, const volatile std::sig_atomic_t* stop_flag);

}  // namespace rprime::sim
