#include "rprime/posix/terminal.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cstring>

namespace rprime::posix {

static_assert(sizeof(termios) <= 64 && alignof(termios) <= 8, "raw_keyboard::saved_ holds a termios");

bool is_terminal(std_stream s) { return ::isatty(static_cast<int>(s)) == 1; }

raw_keyboard::raw_keyboard() : saved_{} {
  termios saved{};
  if (::tcgetattr(STDIN_FILENO, &saved) != 0) return;
  std::memcpy(saved_, &saved, sizeof saved);
  termios raw = saved;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  ok_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
}

raw_keyboard::~raw_keyboard() {
  if (!ok_) return;
  termios saved{};
  std::memcpy(&saved, saved_, sizeof saved);
  (void)::tcsetattr(STDIN_FILENO, TCSANOW, &saved);
}

std::size_t read_keys(char* buf, std::size_t size, int timeout_ms) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return 0;
  const ssize_t n = ::read(STDIN_FILENO, buf, size);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace rprime::posix
