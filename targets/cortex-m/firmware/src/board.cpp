#include "rprime/firmware/board.hpp"

#include "rprime/cortex_m/semihosting.hpp"
#include "rprime/firmware/app.hpp"

namespace rprime::firmware {
namespace {

volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }

// CMSDK APB UART registers.
constexpr std::uintptr_t uart_data = 0x00;
constexpr std::uintptr_t uart_state = 0x04;  // bit0 TX full, bit1 RX full, bit3 RX overrun (write 1 clears)
constexpr std::uintptr_t uart_ctrl = 0x08;   // bit0 TX enable, bit1 RX enable
constexpr std::uintptr_t uart_intclear = 0x0C;  // bit1: clear the RX interrupt
constexpr std::uintptr_t uart_bauddiv = 0x10;
constexpr std::uint32_t ctrl_tx_rx = 0x3u;       // TX and RX enable
constexpr std::uint32_t ctrl_rx_int = 1u << 3;   // RX interrupt enable
constexpr std::uint32_t int_rx = 1u << 1;
// NVIC: set-enable, clear-enable and clear-pending of IRQs 0..31.
constexpr std::uintptr_t nvic_iser0 = 0xE000E100u;
constexpr std::uintptr_t nvic_icer0 = 0xE000E180u;
constexpr std::uintptr_t nvic_icpr0 = 0xE000E280u;
constexpr std::uint32_t state_tx_full = 1u << 0;
constexpr std::uint32_t state_rx_full = 1u << 1;
constexpr std::uint32_t state_rx_overrun = 1u << 3;

// CMSDK APB timer registers.
constexpr std::uintptr_t timer_ctrl = 0x00;  // bit0 enable
constexpr std::uintptr_t timer_value = 0x04;
constexpr std::uintptr_t timer_reload = 0x08;

// CMSDK APB watchdog registers.
constexpr std::uintptr_t wdog_load = 0x000;
constexpr std::uintptr_t wdog_control = 0x008;  // bit0 INTEN (counter and interrupt), bit1 RESEN
constexpr std::uintptr_t wdog_intclr = 0x00C;   // any write: clear the interrupt, reload the counter
constexpr std::uintptr_t wdog_ris = 0x010;      // bit0: the interrupt is raised
constexpr std::uintptr_t wdog_lock = 0xC00;     // write wdog_unlock_key: registers writable; else locked
constexpr std::uint32_t wdog_unlock_key = 0x1ACCE551u;
constexpr std::uint32_t control_inten = 1u << 0;
constexpr std::uint32_t control_resen = 1u << 1;

volatile std::uint32_t g_ms = 0;

// The reset record: magic, cause, watchdog resets since power-up, and the
// complement of the magic (a half-written record after power-up fails).
constexpr std::uint32_t record_magic = 0x52535431u;  // "RST1"
struct record_words {
  std::uint32_t magic;
  std::uint32_t cause;
  std::uint32_t watchdog_resets;
  std::uint32_t check;
};
[[gnu::section(".noinit")]] volatile record_words g_record;

bool record_valid() { return g_record.magic == record_magic && g_record.check == ~record_magic; }

}  // namespace

cmsdk_uart::cmsdk_uart(std::uintptr_t base, std::uint32_t clock_hz, std::uint32_t baud) : base_(base) {
  reg(base_ + uart_bauddiv) = clock_hz / baud;
  reg(base_ + uart_ctrl) = ctrl_tx_rx | ctrl_rx_int;
}

void cmsdk_uart::sleep_until_rx(std::uint32_t rx_irq) const {
  const std::uint32_t bit = 1u << rx_irq;
  asm volatile("cpsid i" ::: "memory");
  reg(base_ + uart_intclear) = int_rx;  // a byte already read must not wake us
  reg(nvic_icpr0) = bit;
  if ((reg(base_ + uart_state) & state_rx_full) == 0) {
    reg(nvic_iser0) = bit;
    asm volatile("dsb\n\twfi" ::: "memory");
    reg(nvic_icer0) = bit;
    reg(base_ + uart_intclear) = int_rx;
    reg(nvic_icpr0) = bit;
  }
  asm volatile("cpsie i" ::: "memory");
}

core::result<std::size_t> cmsdk_uart::do_write(const std::uint8_t* data, std::size_t n) {
  std::size_t k = 0;
  while (k < n && (reg(base_ + uart_state) & state_tx_full) == 0) reg(base_ + uart_data) = data[k++];
  return k;
}

core::result<std::size_t> cmsdk_uart::do_read(std::uint8_t* buf, std::size_t n) {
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

void timer_clock::start() {
  reg(base_ + timer_ctrl) = 0;
  reg(base_ + timer_reload) = 0xFFFFFFFFu;
  reg(base_ + timer_value) = 0xFFFFFFFFu;
  reg(base_ + timer_ctrl) = 1u;
  last_ = 0xFFFFFFFFu;
  ticks_ = 0;
}

hal::millis timer_clock::do_now_ms() const {
  const std::uint32_t v = reg(base_ + timer_value);
  ticks_ += static_cast<std::uint32_t>(last_ - v);  // counts down; wraps modulo 2^32
  last_ = v;
  return static_cast<hal::millis>(ticks_ / ticks_per_ms_);
}

void cmsdk_watchdog::start(std::uint32_t clock_hz, std::uint32_t timeout_ms) const {
  reg(base_ + wdog_lock) = wdog_unlock_key;
  reg(base_ + wdog_load) = load_for(clock_hz, timeout_ms);  // also reloads the counter
  reg(base_ + wdog_intclr) = 1;
  reg(base_ + wdog_control) = control_inten | control_resen;
  reg(base_ + wdog_lock) = 0;
}

void cmsdk_watchdog::feed() const {
  reg(base_ + wdog_lock) = wdog_unlock_key;
  reg(base_ + wdog_intclr) = 1;
  reg(base_ + wdog_lock) = 0;
}

bool cmsdk_watchdog::interrupt_raised() const { return (reg(base_ + wdog_ris) & 1u) != 0; }

void reset_record::note(reset_cause c) {
  if (!record_valid()) {
    g_record.watchdog_resets = 0;
    g_record.magic = record_magic;
    g_record.check = ~record_magic;
  }
  g_record.cause = static_cast<std::uint32_t>(c);
  if (c == reset_cause::watchdog) g_record.watchdog_resets = g_record.watchdog_resets + 1;
}

reset_cause reset_record::take() {
  if (!record_valid()) return reset_cause::power_on;
  const std::uint32_t c = g_record.cause;
  g_record.cause = static_cast<std::uint32_t>(reset_cause::power_on);
  return c == static_cast<std::uint32_t>(reset_cause::watchdog) || c == static_cast<std::uint32_t>(reset_cause::panic)
             ? static_cast<reset_cause>(c)
             : reset_cause::power_on;
}

std::uint32_t reset_record::watchdog_resets() { return record_valid() ? g_record.watchdog_resets : 0; }

void system_reset() {
  asm volatile("dsb" ::: "memory");
  reg(0xE000ED0Cu) = 0x05FA0004u;  // AIRCR: VECTKEY | SYSRESETREQ
  asm volatile("dsb" ::: "memory");
  for (;;) {
  }
}

void stop_then_reset_unless_debugged(hal::byte_stream* link) {
  if (link != nullptr) (void)send_panic_stop(*link);
  if (cortex_m::semihosting::present()) return;
  reset_record::note(reset_cause::panic);
  system_reset();
}

void on_watchdog_nmi(hal::byte_stream* link, const cmsdk_watchdog& wdog) {
  if (link == nullptr) system_reset();
  const bool from_watchdog = wdog.interrupt_raised();
  (void)send_panic_stop(*link);
  if (!from_watchdog) {
    reset_record::note(reset_cause::panic);
    system_reset();
  }
  reset_record::note(reset_cause::watchdog);
  for (;;) {
  }  // the second expiry resets
}

}  // namespace rprime::firmware

extern "C" void rprime_systick_handler() { rprime::firmware::g_ms = rprime::firmware::g_ms + 1; }
