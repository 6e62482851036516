#include "rprime/firmware/board.hpp"

namespace rprime::firmware {
namespace {

volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }

// CMSDK APB UART registers.
constexpr std::uintptr_t uart_data = 0x00;
constexpr std::uintptr_t uart_state = 0x04;  // bit0 TX full, bit1 RX full, bit3 RX overrun (write 1 clears)
constexpr std::uintptr_t uart_ctrl = 0x08;   // bit0 TX enable, bit1 RX enable
constexpr std::uintptr_t uart_bauddiv = 0x10;
constexpr std::uint32_t state_tx_full = 1u << 0;
constexpr std::uint32_t state_rx_full = 1u << 1;
constexpr std::uint32_t state_rx_overrun = 1u << 3;

volatile std::uint32_t g_ms = 0;

}  // namespace

cmsdk_uart::cmsdk_uart(std::uintptr_t base, std::uint32_t clock_hz, std::uint32_t baud) : base_(base) {
  reg(base_ + uart_bauddiv) = clock_hz / baud;
  reg(base_ + uart_ctrl) = 0x3u;
}

result<std::size_t> cmsdk_uart::do_write(const std::uint8_t* data, std::size_t n) {
  std::size_t k = 0;
  while (k < n && (reg(base_ + uart_state) & state_tx_full) == 0) reg(base_ + uart_data) = data[k++];
  return k;
}

result<std::size_t> cmsdk_uart::do_read(std::uint8_t* buf, std::size_t n) {
  const std::uint32_t st = reg(base_ + uart_state);
  if ((st & state_rx_overrun) != 0) {
    ++rx_overruns_;
    reg(base_ + uart_state) = state_rx_overrun;
  }
  std::size_t k = 0;
  while (k < n && (reg(base_ + uart_state) & state_rx_full) != 0) {
    buf[k++] = static_cast<std::uint8_t>(reg(base_ + uart_data) & 0xFFu);
  }
  return k;
}

void systick_clock::start(std::uint32_t clock_hz) {
  reg(0xE000E010u) = 0;
  reg(0xE000E014u) = clock_hz / 1000u - 1u;
  reg(0xE000E018u) = 0;
  reg(0xE000E010u) = 0x7u;  // ENABLE | TICKINT | CLKSOURCE (processor clock)
}

hal::millis systick_clock::do_now_ms() const { return g_ms; }

}  // namespace rprime::firmware

extern "C" void rprime_systick_handler() { rprime::firmware::g_ms = rprime::firmware::g_ms + 1; }
