// Child processes, this program's own executable and the data files
// installed beside it (host / embedded Linux).
#pragma once

#include <string>
#include <vector>

namespace rprime::posix {

/// What a finished child process did.
struct process_output {
  bool started = false;  ///< fork and exec succeeded (false: `output` says why)
  int exit_code = -1;    ///< its exit status; -1 when a signal ended it
  std::string output;    ///< everything it wrote to stdout and stderr, interleaved
};

/// Runs argv[0] (a path: no PATH search, no shell, so arguments need no
/// quoting) with the arguments argv[1..], stdin from /dev/null, its stdout
/// and stderr captured, and waits for it to end.
process_output run_process(const std::vector<std::string>& argv);

/// true when `path` names a file this process may execute.
bool is_executable(const std::string& path);

/// This process's id (getpid), e.g. to name a per-process temporary file.
int process_id();

/// The absolute path of this program's executable (/proc/self/exe);
/// "" when it cannot be read.
std::string executable_path();

/// The `share/rprime` folder of the prefix this program runs from: the
/// first of its executable's parent folders (up to four levels up) that
/// holds `share/rprime`. An installed program finds its prefix's; a build
/// tree has its own (`<build>/share/rprime`, links into the source tree),
/// so a program found in the build tree reads the source's files the same
/// way. "" when there is none.
std::string data_dir();

/// `s` as one word for a POSIX shell: unchanged when it is made only of
/// letters, digits and the characters - _ . / , = + :, else in single
/// quotes (a quote inside closes the quoting, is escaped with a backslash,
/// and reopens it).
std::string shell_quote(const std::string& s);

}  // namespace rprime::posix
