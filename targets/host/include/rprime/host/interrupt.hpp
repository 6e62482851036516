// SIGINT / SIGTERM / SIGHUP handling for long runs: the first signal sets a
// flag that loops poll between control steps and in every wait for the
// robot (so the robot is stopped, the link closed and a checkpoint saved by
// normal code, not in the handler); a second signal restores the default
// action so a stuck program can still be killed. A terminal or SSH session
// that drops sends SIGHUP: it is handled like SIGTERM.
#pragma once

#include "rprime/experiment/interrupt_flag.hpp"  // interrupted(), request_interrupt(), ...

namespace rprime::host {

// Installs the SIGINT/SIGTERM/SIGHUP handlers. Idempotent.
void install_interrupt_handlers();

// The shell's exit status for the interrupting signal: 128 + its number
// (130 SIGINT, 143 SIGTERM, 129 SIGHUP); 130 when none arrived.
int interrupted_exit_code();

}  // namespace rprime::host
