// `rprime teleop`: drive the robot from the keyboard in a raw terminal, in
// real time (one control period per 100 ms). Every step is a teacher step:
// the controller learns from the person's actions as from the paper's
// keyboard phase, and the table is saved at the end.
//
// Keys: w / up = forward, a / left = spin left, d / right = spin right,
// s / down = backward, space = pause (robot stopped, no steps recorded;
// any drive key resumes), q = quit and save. Ctrl-C also quits and saves.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/experiment/runtime_controller.hpp"
#include "rprime/host/robot_link.hpp"

namespace rprime::host {

// What `rprime teleop` drives and learns.
struct teleop_opts {
  experiment::link_options link;  // the robot
  core::agent_config agent{};  // the agent
  core::band_config bands{};  // the fuzzy bands
  experiment::encoder_kind encoder = experiment::encoder_kind::three;  // the state encoder (--encoder)
  std::uint64_t steps = 100000;  // most steps
  std::string resume;  // policy file to start from ("": a zero table)
  std::string save = "teleop.rpt";  // policy file written at the end
};

// Needs stdin to be a terminal. Returns a cli.hpp exit code.
int run_teleop(const teleop_opts& o, std::ostream& out, std::ostream& err);

// Decodes the key bytes in buf[0, n) (letters and ANSI arrow sequences).
// Returns the last command found: 'f' forward, 'l' left, 'r' right,
// 'b' backward, 'p' pause, 'q' quit, 0 none.
char decode_keys(const char* buf, std::size_t n);

}  // namespace rprime::host
