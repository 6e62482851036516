// Checks made before a run drives the robot, so that a run is never lost
// at its end: every output can be written, and no output overwrites
// another output or an input.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rprime/posix/files.hpp"

namespace rprime::host {

// One file a command writes.
struct run_output {
  std::string flag;  // the flag that named it, e.g. "--save"
  std::string path;  // "" = not written
  bool in_place = false;  // written in place as a stream (a --log: /dev/null or a pipe is fine), not atomically
  bool may_replace_input = false;  // an input read whole before the run may be replaced (train --resume T --save T)
};

// The files a command reads and writes. Empty paths are skipped.
struct run_files {
  std::vector<std::pair<std::string, std::string>> inputs;  // read (flag, path): policy tables
  std::vector<run_output> outputs;  // written: tables, logs, a directory's files
};

// Returns: success; or a failure naming the flag and the file when an
// output cannot be written (a directory; for an atomic output also a
// device or FIFO, a read-only directory, no such directory: see
// check_writable) or when two of them, or an output and an input, are the
// same file.
posix::result<void> check_run_files(const run_files& f);

}  // namespace rprime::host
