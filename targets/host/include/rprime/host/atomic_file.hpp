// The host's names for the POSIX file functions (rprime/posix/files.hpp):
// crash-safe whole-file writes, whole-file reads and the output checks.
#pragma once

#include "rprime/posix/files.hpp"

namespace rprime::host {

using posix::check_stream_writable;
using posix::check_writable;
using posix::read_file;
using posix::same_file;
using posix::write_file_atomic;

}  // namespace rprime::host
