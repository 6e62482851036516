// The controlling terminal, for interactive programs (rprime teleop, the
// progress bar): whether a standard stream is a terminal, and the keyboard
// in raw mode.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rprime::posix {

/// The three standard streams.
enum class std_stream : std::uint8_t { in = 0, out = 1, err = 2 };

/// true when `s` is a terminal (isatty).
bool is_terminal(std_stream s);

/// Puts the terminal on stdin in non-canonical, no-echo mode (keys arrive
/// one by one, unechoed; Ctrl-C still raises SIGINT) for the object's
/// lifetime, and restores the saved mode on destruction.
class raw_keyboard {
 public:
  raw_keyboard();
  ~raw_keyboard();
  raw_keyboard(const raw_keyboard&) = delete;
  raw_keyboard& operator=(const raw_keyboard&) = delete;
  /// true when stdin is a terminal and its mode was changed.
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  alignas(8) unsigned char saved_[64];  // the saved struct termios (its size is checked in terminal.cpp)
  bool ok_ = false;
};

/// Waits at most `timeout_ms` (0: no wait) for stdin to be readable, then
/// reads what is waiting, up to `size` bytes, into `buf`.
/// Returns: the number of bytes read; 0 when nothing came (or on error).
std::size_t read_keys(char* buf, std::size_t size, int timeout_ms);

}  // namespace rprime::posix
