// The stop request that long runs poll between control steps and in every
// wait for the robot: set by the program's signal handlers (SIGINT, SIGTERM,
// SIGHUP: rprime/host/interrupt.hpp) or by request_interrupt() on any
// thread. It is posix::stop_signal()'s flag (rprime/posix/signals.hpp): a
// lock-free atomic, so it is both async-signal-safe and free of data races
// between the experiment's workers.
#pragma once

namespace rprime::experiment {

// true once a stop was requested (a signal arrived, or request_interrupt()).
bool interrupted();

// The signal that requested the stop (SIGINT for request_interrupt()), 0 if none.
int interrupt_signal();

// Records signal `sig` as the stop request unless one is recorded already.
// Returns the signal recorded before the call (0: none, and `sig` is now
// recorded). Async-signal-safe.
int record_interrupt(int sig);

// For tests and for resetting between runs: clears the flag / sets it.
void clear_interrupt();
void request_interrupt();  // as if SIGINT arrived

}  // namespace rprime::experiment
