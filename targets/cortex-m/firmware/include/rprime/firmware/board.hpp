// Board drivers of the firmware image (MPS2 / QEMU mps2-an385/an386):
//   cmsdk_uart      hal::byte_stream over a CMSDK APB UART, polled
//   systick_clock   hal::clock from a 1 kHz SysTick interrupt
//   timer_clock     hal::clock read from a free-running CMSDK APB timer
//   cmsdk_watchdog  the CMSDK APB watchdog: NMI, then a system reset
//   reset_record    why the last reset happened, in no-init RAM
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"

namespace rprime::firmware {

// MPS2 UART0 base address (the robot's link in the board firmware).
inline constexpr std::uintptr_t mps2_uart0 = 0x40004000u;
// MPS2 UART0's receive interrupt (IRQ 0 on AN385/AN386).
inline constexpr std::uint32_t mps2_uart0_rx_irq = 0;
// MPS2 UART1 base address (the watchdog tests' stop-byte channel: QEMU's
// wrapper disables UART0).
inline constexpr std::uintptr_t mps2_uart1 = 0x40005000u;
// MPS2 CMSDK APB watchdog (AN385/AN386; QEMU wires its WDOGINT to the NMI
// and its WDOGRES to a system reset). Clocked by the 25 MHz peripheral clock.
inline constexpr std::uintptr_t mps2_watchdog = 0x40008000u;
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
  // Sleeps (WFI) until this UART receives a byte or another enabled
  // interrupt (SysTick) comes; returns at once if a byte is waiting.
  // `rx_irq` is the UART's receive interrupt line (mps2_uart0_rx_irq).
  // PRIMASK stays set while the line is enabled, so it only wakes the core
  // and needs no handler. Frees the core of a busy poll: under QEMU the
  // poll otherwise starves the emulator's own I/O (the robot's bytes reach
  // the guest late: 65 of 100 SIPs decoded in 10 s on a loaded host).
  void sleep_until_rx(std::uint32_t rx_irq) const;

 private:
  // Returns: the bytes the transmit holding register took (0 if busy).
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  // Returns: the bytes waiting (at most one per call on this UART).
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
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

// MPS2 CMSDK APB timer 0 (AN385/AN386), clocked at mps2_sysclk_hz.
inline constexpr std::uintptr_t mps2_timer0 = 0x40000000u;

// Milliseconds since start(), read from a CMSDK APB timer counting down
// from 0xFFFFFFFF at clock_hz (wraps every 171 s at 25 MHz): no interrupt,
// so the time stays exact when interrupts come late. (Under QEMU without
// -icount, a busy polling loop delays the timer callbacks: SysTick
// interrupts counted 5 s while 15.7 s passed; the counter read stays right.)
// Not ISR-safe (a read updates the running total); call now_ms() at least
// once per wrap period.
class timer_clock final : public hal::clock {
 public:
  // The timer at `base` (mps2_timer0), ticking at clock_hz (a multiple of 1000).
  constexpr timer_clock(std::uintptr_t base, std::uint32_t clock_hz) : base_(base), ticks_per_ms_(clock_hz / 1000u) {}
  // Starts the timer free-running from 0xFFFFFFFF; the time restarts at 0.
  void start();

 private:
  hal::millis do_now_ms() const override;
  std::uintptr_t base_;
  std::uint32_t ticks_per_ms_;
  mutable std::uint32_t last_ = 0xFFFFFFFFu;  // counter at the previous read
  mutable std::uint64_t ticks_ = 0;          // ticks since start()
};

// The CMSDK APB watchdog (ARM DDI 0479): a 32-bit down-counter at clock_hz.
// The first time it reaches zero it raises WDOGINT (the NMI on MPS2) and
// reloads; if it reaches zero again before feed(), WDOGRES resets the
// system. So a program that stops feeding gets the NMI after timeout_ms and
// the reset timeout_ms later. Registers are write-locked except while
// start() and feed() run. No state of its own: usable from any handler.
class cmsdk_watchdog {
 public:
  // The watchdog at `base` (mps2_watchdog on MPS2); touches no register.
  explicit constexpr cmsdk_watchdog(std::uintptr_t base) : base_(base) {}
  // Counter ticks for timeout_ms at clock_hz. pre: the result fits in 32 bits
  // (at 25 MHz: timeout_ms <= 171798) and is > 0.
  static constexpr std::uint32_t load_for(std::uint32_t clock_hz, std::uint32_t timeout_ms) {
    return static_cast<std::uint32_t>(std::uint64_t{clock_hz} * timeout_ms / 1000u);
  }
  // Loads load_for(clock_hz, timeout_ms), clears a pending interrupt and
  // enables the interrupt and the reset.
  void start(std::uint32_t clock_hz, std::uint32_t timeout_ms) const;
  // Reloads the counter and clears the interrupt (one full timeout_ms again).
  void feed() const;
  // True while the first expiry's interrupt is raised (WDOGRIS).
  [[nodiscard]] bool interrupt_raised() const;

 private:
  std::uintptr_t base_;
};

// Why the board reset. Kept in no-init RAM (.noinit), so it survives the
// system reset the firmware or the watchdog causes; after power-up its magic
// word is wrong and it reads as power_on.
enum class reset_cause : std::uint32_t { power_on = 0, watchdog = 1, panic = 2 };
// The reset record in .noinit: one per image, all static.
class reset_record {
 public:
  // Notes `c` as the cause of the reset about to happen. ISR-safe.
  static void note(reset_cause c);
  // The cause noted before the last reset (power_on if none), and clears it:
  // call once at boot.
  static reset_cause take();
  // Watchdog resets since power-up.
  [[nodiscard]] static std::uint32_t watchdog_resets();
};

// Requests a system reset (SCB AIRCR SYSRESETREQ) and waits for it.
[[noreturn]] void system_reset();

// The firmware's panic and fault hooks (rprime_target_on_panic/_on_fault):
// sends the panic stop on `link` (if not null); then, on a board with no
// debugger (cortex_m::semihosting::present() false), notes
// reset_cause::panic and resets instead of parking the core in the
// report's semihosting exit. With a debugger or QEMU's semihosting it
// returns, and the report and the exit status go on as before.
void stop_then_reset_unless_debugged(hal::byte_stream* link);

// The board image's watchdog timeout, ms: the NMI after this long without
// a completed main-loop pass, the reset as long again. A pass takes one
// controller step (well under 1 ms) or a save (the erase: tens of ms on a
// NOR part); SIPs come every 100 ms. A silent robot is not the watchdog's
// business: the PSOS client stops the motors after its 1000 ms link
// timeout, and the passes go on.
inline constexpr std::uint32_t watchdog_timeout_ms = 500;

// The firmware's watchdog NMI (call it from rprime_nmi_handler): sends the
// panic stop (VEL 0 + RVEL 0, every byte, busy-waiting) on `link`, notes
// reset_cause::watchdog, then waits for the watchdog's second expiry to
// reset the system, which also bounds the stop (it gets the timeout). An
// NMI that is not the watchdog's, or one before the program has a link
// (null), resets at once.
[[noreturn]] void on_watchdog_nmi(hal::byte_stream* link, const cmsdk_watchdog& wdog);

}  // namespace rprime::firmware
