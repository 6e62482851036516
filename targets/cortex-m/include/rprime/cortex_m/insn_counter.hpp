// Instruction counting on QEMU. QEMU does not model the DWT cycle counter,
// so this uses SysTick (clocked from the CPU clock, CLKSOURCE = 1) while
// QEMU runs with `-icount shift=N`: every instruction then advances virtual
// time by 2^N ns and SysTick by 2^N ns × its clock rate. calibrate() times
// a loop of known length to get ticks per instruction, so the result does
// not depend on QEMU's SysTick clock rate. Without -icount the numbers
// are host-speed noise. On real hardware use DWT->CYCCNT instead.
#pragma once

#include <cstdint>

namespace rprime::cortex_m {

// Counts instructions between two reads under QEMU -icount (see above).
class insn_counter {
 public:
  // Starts SysTick free-running (24-bit, no interrupt) and calibrates.
  // Returns: false if SysTick did not advance (QEMU without -icount still
  // advances; a frozen counter means no SysTick at all).
  bool start();

  // Raw 24-bit down-counter value.
  [[nodiscard]] static std::uint32_t now();
  // Ticks from `begin` to `end` (wrap-safe for intervals < 2^24 ticks).
  [[nodiscard]] static std::uint32_t ticks(std::uint32_t begin, std::uint32_t end) {
    return (begin - end) & 0xFFFFFFu;
  }
  // Instructions in `t` ticks, less the cost of the two now() calls,
  // rounded to nearest.
  [[nodiscard]] std::uint32_t instructions(std::uint32_t t) const;
  // Ticks per 1024 instructions, from calibrate().
  [[nodiscard]] std::uint32_t ticks_per_1024() const { return ticks_per_1024_; }

 private:
  std::uint32_t ticks_per_1024_ = 0;
  std::uint32_t overhead_ticks_ = 0;
};

}  // namespace rprime::cortex_m
