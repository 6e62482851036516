#include "rprime/posix/fd_stream.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>

namespace rprime::posix {

fd_stream::~fd_stream() { reset(-1, kind_); }

void fd_stream::reset(int fd, fd_kind kind) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  kind_ = kind;
  hung_up_ = false;
  errno_ = 0;
}

core::result<std::size_t> fd_stream::do_write(const std::uint8_t* data, std::size_t n) {
  if (fd_ < 0) return core::status::link_down;
  const ssize_t w = ::write(fd_, data, n);
  if (w >= 0) return static_cast<std::size_t>(w);
  errno_ = errno;
  if (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == EINTR) return std::size_t{0};
  if (errno_ == EIO && kind_ == fd_kind::pty_master) return n;  // no slave: dropped
  if (errno_ == EIO || errno_ == EPIPE || errno_ == ECONNRESET || errno_ == ENXIO) {
    hung_up_ = true;
    return core::status::link_down;
  }
  return core::status::io_error;
}

core::result<std::size_t> fd_stream::do_read(std::uint8_t* buf, std::size_t n) {
  if (fd_ < 0) return core::status::link_down;
  const ssize_t r = ::read(fd_, buf, n);
  if (r > 0) return static_cast<std::size_t>(r);
  if (r == 0) {
    if (kind_ == fd_kind::socket) {
      hung_up_ = true;
      return core::status::link_down;
    }
    // A terminal reads 0 both when nothing is waiting (VMIN = 0) and after
    // a hang-up (e.g. the pty master closed); poll() tells them apart.
    pollfd p{fd_, POLLIN, 0};
    if (kind_ == fd_kind::tty && ::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR)) != 0) {
      hung_up_ = true;
      return core::status::link_down;
    }
    return std::size_t{0};
  }
  errno_ = errno;
  if (errno_ == EAGAIN || errno_ == EWOULDBLOCK || errno_ == EINTR) return std::size_t{0};
  if (errno_ == EIO && kind_ == fd_kind::pty_master) return std::size_t{0};
  if (errno_ == EIO || errno_ == ECONNRESET || errno_ == ENXIO) {
    hung_up_ = true;
    return core::status::link_down;
  }
  return core::status::io_error;
}

bool wait_readable(const int* fds, std::size_t n, int timeout_ms) {
  pollfd p[8];
  nfds_t k = 0;
  for (std::size_t i = 0; i < n && k < 8; ++i) {
    if (fds[i] >= 0) p[k++] = pollfd{fds[i], POLLIN, 0};
  }
  if (k == 0) {
    if (timeout_ms > 0) ::poll(nullptr, 0, timeout_ms);
    return false;
  }
  return ::poll(p, k, timeout_ms) > 0;
}

}  // namespace rprime::posix
