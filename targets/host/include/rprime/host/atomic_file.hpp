// Whole-file reads and crash-safe whole-file writes. Host-only (POSIX).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rprime::host {

// Outcome of a file operation: ok, or a message naming the file and the
// failing step (with strerror), ready to print.
struct [[nodiscard]] file_status {
  bool ok = true;  // the operation succeeded
  std::string message;  // when !ok: file, step and strerror
  // A success.
  static file_status success() { return {}; }
  // A failure with message m.
  static file_status failure(std::string m) { return {false, std::move(m)}; }
};

// Writes `bytes` to `path` atomically: a temporary file in the same
// directory ("<name>.tmp.<pid>.<n>"), write, fsync, rename over `path`,
// fsync the directory. Either the old file or the complete new one exists
// afterwards, whatever happens; on failure the temporary file is removed.
// After the rename, temporaries of `path` left by processes that no longer
// exist (killed mid-save) are removed too.
file_status write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes);

// Checks, before a long run, that write_file_atomic(path, ...) can succeed:
// `path` is not a directory (nor another non-regular file), and a
// temporary file can be created (then removed) in its directory. A symlink
// at `path` is fine: the save replaces the link itself, not its target.
// Fails with a message naming the file and the reason.
file_status check_writable(const std::string& path);

// true when `a` and `b` name the same file: the same existing inode (links
// and other spellings included), or, when either does not exist yet, the
// same path after "./" and "//" are removed.
bool same_file(const std::string& a, const std::string& b);

// Reads the whole of `path` into `out` (cleared first).
// Fails (naming the file) when it is missing, unreadable, or larger than
// `max_bytes`.
file_status read_file(const std::string& path, std::vector<std::uint8_t>& out,
                      std::size_t max_bytes = 16u << 20);

}  // namespace rprime::host
