// Ctrl-C / SIGTERM handling for long runs: the first signal sets a flag
// that loops poll between control steps (so the robot is stopped, the link
// closed and a checkpoint saved by normal code, not in the handler); a
// second signal restores the default action so a stuck program can still be
// killed.
#pragma once

namespace rprime::host {

// Installs the SIGINT/SIGTERM handlers. Idempotent.
void install_interrupt_handlers();

// true once SIGINT or SIGTERM arrived (async-signal-safe flag).
bool interrupted();

// For tests and for resetting between runs: clears the flag / sets it.
void clear_interrupt();
void request_interrupt();  // as if SIGINT arrived

}  // namespace rprime::host
