// A CAN port: send classic frames, poll received ones into a caller-owned
// ring. No allocation, no callbacks (libhal can_transceiver style).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/ring.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::hal {

// One classic CAN frame (or an error frame).
struct can_frame {
  std::uint32_t id = 0;  // 11-bit standard id (0..0x7FF) unless `extended`
  std::uint8_t dlc = 0;  // payload length, 0..8
  std::uint8_t data[8]{};  // payload; bytes past dlc are 0
  bool extended = false; // 29-bit id
  bool error = false;    // an error frame reported by the controller/driver;
                         // `id` then holds the driver's error class bits
};

// A CAN controller/driver a backend implements (do_send, do_poll).
class can_port {
 public:
  virtual ~can_port() = default;

  // Queues one frame for transmission without blocking.
  // Returns: ok; invalid_argument if dlc > 8 or the id does not fit;
  // would_block if the transmit queue is full; bus_error when bus-off or the
  // interface is down; io_error on another OS failure.
  [[nodiscard]] core::status send(const can_frame& f) {
    if (f.dlc > 8 || f.id > (f.extended ? 0x1FFFFFFFu : 0x7FFu)) return core::status::invalid_argument;
    return do_send(f);
  }

  // Moves received frames (including error frames, error = true) into `rx`
  // until it is full, waiting at most `timeout_ms` for the first one
  // (0 = just drain what is there).
  // Returns: the number of frames appended (0 on timeout); bus_error if the
  // interface went down; io_error on another OS failure.
  [[nodiscard]] core::result<std::size_t> poll(core::ring<can_frame>& rx, millis timeout_ms) {
    return do_poll(rx, timeout_ms);
  }

 private:
  virtual core::status do_send(const can_frame& f) = 0;
  virtual core::result<std::size_t> do_poll(core::ring<can_frame>& rx, millis timeout_ms) = 0;
};

}  // namespace rprime::hal
