#include "rprime/cortex_m/insn_counter.hpp"

namespace rprime::cortex_m {
namespace {

volatile std::uint32_t& reg(std::uint32_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }
constexpr std::uint32_t syst_csr = 0xE000E010u;
constexpr std::uint32_t syst_rvr = 0xE000E014u;
constexpr std::uint32_t syst_cvr = 0xE000E018u;

constexpr std::uint32_t loop_iterations = 8192;  // 2 instructions each: subs, bne

// Runs exactly 2 * n + 1 instructions between the two counter reads
// (movs is outside; subs/bne per iteration; ldr before and after).
[[gnu::noinline]] std::uint32_t time_loop(std::uint32_t n) {
  std::uint32_t t0;  // NOLINT(cppcoreguidelines-init-variables): written by the asm below
  std::uint32_t t1;  // NOLINT(cppcoreguidelines-init-variables): written by the asm below
  asm volatile(
      "ldr %[t0], [%[cvr]]\n\t"
      "1:\n\t"
#if defined(__thumb2__)
      "subs %[n], %[n], #1\n\t"
#else
      "sub %[n], #1\n\t"  // GCC's inline asm is in divided syntax on armv6-m: this is SUBS
#endif
      "bne 1b\n\t"
      "ldr %[t1], [%[cvr]]\n\t"
      : [t0] "=&l"(t0), [t1] "=&l"(t1), [n] "+l"(n)
      : [cvr] "l"(syst_cvr)
      : "cc", "memory");
  return insn_counter::ticks(t0, t1);
}

[[gnu::noinline]] std::uint32_t time_empty() {
  const std::uint32_t t0 = insn_counter::now();
  const std::uint32_t t1 = insn_counter::now();
  return insn_counter::ticks(t0, t1);
}

}  // namespace

std::uint32_t insn_counter::now() { return reg(syst_cvr); }

bool insn_counter::start() {
  reg(syst_csr) = 0;
  reg(syst_rvr) = 0xFFFFFFu;
  reg(syst_cvr) = 0;          // any write clears it; reloads on the next tick
  reg(syst_csr) = 0x5u;       // ENABLE | CLKSOURCE (processor clock), no interrupt
  (void)time_loop(16);        // warm up
  const std::uint32_t t = time_loop(loop_iterations);
  // The timed region is 2 * iterations + 1 instructions (the final ldr).
  ticks_per_1024_ = static_cast<std::uint32_t>((std::uint64_t{t} * 1024u + (2 * loop_iterations + 1) / 2) /
                                               (2 * loop_iterations + 1));
  overhead_ticks_ = time_empty();
  return ticks_per_1024_ != 0;
}

std::uint32_t insn_counter::instructions(std::uint32_t t) const {
  if (ticks_per_1024_ == 0) return 0;
  const std::uint32_t net = t > overhead_ticks_ ? t - overhead_ticks_ : 0;
  return static_cast<std::uint32_t>((std::uint64_t{net} * 1024u + ticks_per_1024_ / 2) / ticks_per_1024_);
}

}  // namespace rprime::cortex_m
