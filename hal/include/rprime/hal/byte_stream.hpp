// A non-blocking, bidirectional byte stream: a UART, a serial device, a
// pseudo-terminal or a TCP connection. Used by the PSOS backend.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"

namespace rprime::hal {

// A non-blocking byte stream a transport implements (do_write, do_read).
class byte_stream {
 public:
  virtual ~byte_stream() = default;

  // Writes up to `n` bytes without blocking.
  // Returns: the number written (0 if the transmit buffer is full);
  // link_down if the peer closed; io_error on an OS failure.
  [[nodiscard]] core::result<std::size_t> write(const std::uint8_t* data, std::size_t n) {
    if (n == 0) return std::size_t{0};
    return do_write(data, n);
  }

  // Reads up to `n` available bytes without blocking.
  // Returns: the number read (0 if none is waiting); link_down if the peer
  // closed; io_error on an OS failure.
  [[nodiscard]] core::result<std::size_t> read(std::uint8_t* buf, std::size_t n) {
    if (n == 0) return std::size_t{0};
    return do_read(buf, n);
  }

  // Drops the connection and opens it again (a TCP client reconnects, a
  // serial port reopens its device), for a peer that ended the session but
  // may not have closed it. Bytes in flight are lost.
  // Returns: ok (maybe still connecting); unsupported if the stream cannot
  // (a UART, a pipe); its open error otherwise.
  core::status reopen() { return do_reopen(); }

 private:
  virtual core::status do_reopen() { return core::status::unsupported; }
  virtual core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) = 0;
  virtual core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) = 0;
};

}  // namespace rprime::hal
