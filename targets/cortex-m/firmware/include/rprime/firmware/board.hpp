// Board drivers of the firmware image (MPS2 / QEMU mps2-an385/an386):
//   cmsdk_uart     hal::byte_stream over a CMSDK APB UART, polled
//   systick_clock  hal::clock from a 1 kHz SysTick interrupt
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::firmware {

// MPS2 UART0 base address and system clock (QEMU and the FPGA images).
inline constexpr std::uintptr_t mps2_uart0 = 0x40004000u;
inline constexpr std::uint32_t mps2_sysclk_hz = 25000000u;  // MPS2 peripheral clock, Hz

// A CMSDK APB UART, 8N1, polled: no interrupts, no buffering beyond the
// UART's one-byte holding registers. The main loop must call read() at
// least once per byte time (~1 ms at 9600 baud, the Pioneer's rate);
// bytes lost while it does not (e.g. during a flash erase) are counted as
// overruns and the PSOS parser resynchronises on the next header.
class cmsdk_uart final : public hal::byte_stream {
 public:
  // Programs the UART at `base` for `baud` (8N1) from `clock_hz`; enables TX and RX.
  cmsdk_uart(std::uintptr_t base, std::uint32_t clock_hz, std::uint32_t baud);
  // Receive overruns seen (bytes lost).
  [[nodiscard]] std::uint32_t rx_overruns() const { return rx_overruns_; }

 private:
  // Returns: the bytes the transmit holding register took (0 if busy).
  result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  // Returns: the bytes waiting (at most one per call on this UART).
  result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
  std::uintptr_t base_;
  std::uint32_t rx_overruns_ = 0;
};

// Milliseconds since start(), from SysTick at clock_hz / 1000. ISR-safe
// (a single 32-bit load).
class systick_clock final : public hal::clock {
 public:
  // Programs SysTick for a 1 ms interrupt. pre: clock_hz / 1000 <= 2^24.
  static void start(std::uint32_t clock_hz);

 private:
  hal::millis do_now_ms() const override;
};

}  // namespace rprime::firmware
