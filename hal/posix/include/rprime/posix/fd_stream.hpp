// A non-blocking hal::byte_stream over a POSIX file descriptor, plus a
// poll() helper so host loops can sleep until a descriptor is readable.
// Host / embedded Linux only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::posix {

// How a descriptor's read/write failure is classified.
enum class fd_kind : std::uint8_t {
  tty,         // read() == 0 means "nothing yet"; EIO means the peer hung up
  socket,      // read() == 0 means the peer closed
  pty_master,  // EIO means no slave is open: reads 0, writes are dropped
};

// Owns `fd` (closed on destruction). The descriptor must be O_NONBLOCK.
class fd_stream : public hal::byte_stream {
 public:
  fd_stream() = default;
  // Takes ownership of `fd` (O_NONBLOCK), classified as `kind`.
  fd_stream(int fd, fd_kind kind) : fd_(fd), kind_(kind) {}
  ~fd_stream() override;
  fd_stream(const fd_stream&) = delete;
  fd_stream& operator=(const fd_stream&) = delete;

  // Replaces the descriptor (closing the old one); -1 leaves it closed.
  void reset(int fd, fd_kind kind);
  // The descriptor, -1 when closed.
  [[nodiscard]] int fd() const { return fd_; }
  // true while a descriptor is held.
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  // errno of the last failed call (0 if none).
  [[nodiscard]] int last_errno() const { return errno_; }
  // true once the peer hung up; reset() clears it.
  [[nodiscard]] bool hung_up() const { return hung_up_; }

 protected:
  // Records `e` as last_errno() (e.g. of a failed open).
  void set_errno(int e) { errno_ = e; }
  // write(2), non-blocking. Returns: bytes written (0 if it would block);
  // link_down after a hang-up; io_error otherwise (last_errno()).
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  // read(2), non-blocking. Returns: bytes read (0 if none); link_down after a
  // hang-up; io_error otherwise (last_errno()).
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;

 private:
  int fd_ = -1;
  fd_kind kind_ = fd_kind::tty;
  int errno_ = 0;
  bool hung_up_ = false;
};

// Sleeps until one of `fds` (n of them; negative entries are ignored) is
// readable or `timeout_ms` passes. Returns: true if one is readable.
bool wait_readable(const int* fds, std::size_t n, int timeout_ms);

}  // namespace rprime::posix
