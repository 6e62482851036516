// A byte_stream decorator that paces writes to a serial line's rate
// (baud / 10 bytes per second for 8N1), to reproduce a Pioneer 1's 9600
// baud timing over a pty or TCP. Reads pass through. Allows a burst of at
// most `fifo` bytes (a UART's FIFO) after idle time. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::sim {

// Paces writes to `inner` at baud / 10 bytes per second (see above).
class paced_stream final : public hal::byte_stream {
 public:
  // pre: baud > 0. `inner` and `clock` must outlive this object.
  paced_stream(hal::byte_stream& inner, const hal::clock& clock, std::uint32_t baud, std::uint32_t fifo = 16)
      : inner_(inner), clock_(clock), baud_(baud), cap_milli_(fifo * 1000ull), last_ms_(clock.now_ms()) {}

 private:
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override {
    const hal::millis now = clock_.now_ms();
    // Credit in milli-bytes: baud / 10 bytes per second = baud / 10 per ms x 1e-3.
    credit_milli_ += static_cast<std::uint64_t>(hal::elapsed_ms(last_ms_, now)) * baud_ / 10;
    if (credit_milli_ > cap_milli_) credit_milli_ = cap_milli_;
    last_ms_ = now;
    std::size_t k = static_cast<std::size_t>(credit_milli_ / 1000);
    if (k > n) k = n;
    if (k == 0) return std::size_t{0};
    const auto w = inner_.write(data, k);
    if (w.ok()) credit_milli_ -= static_cast<std::uint64_t>(w.value()) * 1000;
    return w;
  }
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override { return inner_.read(buf, n); }

  hal::byte_stream& inner_;
  const hal::clock& clock_;
  std::uint32_t baud_;
  std::uint64_t cap_milli_;
  std::uint64_t credit_milli_ = 0;
  hal::millis last_ms_;
};

}  // namespace rprime::sim
