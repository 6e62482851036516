// The signals that end a program (SIGINT, SIGTERM, and SIGHUP: a terminal
// or SSH session that drops) turned into a flag that loops poll, so the
// robot is stopped, the link closed and the table saved by normal code,
// never in a handler. A second signal restores the default action and
// raises it again, so a stuck program can still be killed.
#pragma once

namespace rprime::posix {

/// Installs the SIGINT/SIGTERM/SIGHUP handlers, without SA_RESTART (a
/// blocking call returns EINTR and the loop sees the flag). Idempotent.
void install_stop_handlers();

/// The number of the first stop signal that arrived; 0 while none has.
/// Async-signal-safe and free of data races (a lock-free atomic), so any
/// thread may poll it.
int stop_signal();

/// Records `sig` as the stop signal unless one is recorded already.
/// Returns: the signal recorded before the call (0: none, and `sig` is now
/// recorded). Async-signal-safe.
int record_stop(int sig);
/// Sets the flag as if `sig` had arrived, from any thread.
void request_stop(int sig);
/// request_stop(SIGINT).
void request_interrupt();
/// Clears the flag (between runs, and in tests).
void clear_stop();

/// The shell's exit status for a program ended by `sig`: 128 + its number
/// (130 SIGINT, 143 SIGTERM, 129 SIGHUP); 130 for 0.
int signal_exit_code(int sig);

/// "SIGINT", "SIGTERM", "SIGHUP", else "a signal".
const char* signal_name(int sig);

}  // namespace rprime::posix
