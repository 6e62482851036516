// Whole-file reads and crash-safe whole-file writes (POSIX). Every program
// that saves a file (rprime, rprime-linux) writes it through here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rprime/posix/result.hpp"

namespace rprime::posix {

/// Why a file operation failed, for callers that map it to their own codes.
enum class file_fault : std::uint8_t {
  not_found,    ///< the file (or a directory on its path) does not exist
  not_regular,  ///< a directory, FIFO or device where a regular file is needed
  too_large,    ///< larger than the caller's limit
  io,           ///< any other failure (permissions, disk full, ...): strerror in the message
};

/// Why a file operation failed: a message naming the file and the failing
/// step (with strerror), ready to print, and the kind of failure.
struct file_error : error {
  file_fault fault = file_fault::io;  ///< the kind of failure
};

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory ("<name>.tmp.<pid>.<n>"), write, fsync, rename over `path`,
/// fsync the directory. Either the old file or the complete new one exists
/// afterwards, whatever happens (a crash or a power loss included); on
/// failure the temporary file is removed. After the rename, temporaries of
/// `path` left by processes that no longer exist (killed mid-save) are
/// removed too.
result<void, file_error> write_file_atomic(const std::string& path, const std::uint8_t* bytes, std::size_t size);
/// write_file_atomic(path, bytes.data(), bytes.size()).
result<void, file_error> write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes);
/// The same for a text, written as it is (no copy of it is made).
result<void, file_error> write_file_atomic(const std::string& path, std::string_view text);

/// Checks, before a long run, that write_file_atomic(path, ...) can succeed:
/// `path` is not a directory (nor another non-regular file), and a
/// temporary file can be created (then removed) in its directory. A symlink
/// at `path` is fine: the save replaces the link itself, not its target.
/// Fails with a message naming the file and the reason.
result<void, file_error> check_writable(const std::string& path);

/// Checks that `path` can be opened for appending in place (a stream
/// output): an existing file, device or FIFO must be writable and not a
/// directory; a new file needs what check_writable() needs.
result<void, file_error> check_stream_writable(const std::string& path);

/// true when `a` and `b` name the same file: the same existing inode (links
/// and other spellings included), or, when either does not exist yet, the
/// same path after "./" and "//" are removed.
bool same_file(const std::string& a, const std::string& b);

/// Reads the whole of `path`. Only a regular file is read (a FIFO or
/// device is refused without blocking). Fails (naming the file) when it is
/// missing, unreadable, or larger than `max_bytes`; the error's `fault`
/// says which.
result<std::vector<std::uint8_t>, file_error> read_file(const std::string& path, std::size_t max_bytes = 16u << 20);

}  // namespace rprime::posix
