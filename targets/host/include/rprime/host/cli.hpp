// The `rprime` command line (CLI11): run, train, eval, teleop, inspect,
// export-table, experiment (one file each: targets/host/src/commands/).
// `rprime <command> --help` documents every flag.
//
// Exit codes: 0 success; 1 a runtime failure (link down, file I/O, a run
// failed); 2 bad input (flags, files, configuration), with a message on
// stderr naming what is wrong; 130 interrupted by Ctrl-C (after stopping
// the robot and saving a checkpoint where there is something to save).
#pragma once

#include <ostream>

namespace rprime::host {

inline constexpr int exit_ok = 0;  // success
inline constexpr int exit_failure = 1;  // a runtime failure
inline constexpr int exit_usage = 2;  // bad input
inline constexpr int exit_interrupted = 130;  // Ctrl-C (SIGTERM: 143, SIGHUP: 129; interrupted_exit_code())

// Runs the `rprime` command line argv[0..argc). Returns: an exit code above.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace rprime::host
