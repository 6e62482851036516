// Instructions per controller step on the target, measured under QEMU
// `-icount` with SysTick (rprime::cortex_m::insn_counter). Runs the paper's
// 65-state R' controller for 2000 teacher steps and 8000 learning steps on
// a deterministic stream of observations and prints min/mean/max
// instructions of learn_step() (encode + reward + update + ε-greedy
// choice), the worst case at 168 MHz assuming one instruction per cycle,
// and the table's CRC-32. Exit status 0 when every step was measured.
#include <cstdint>

#include "rprime/core/controller.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/insn_counter.hpp"
#include "probe_scenario.hpp"

namespace {

using namespace rprime;
namespace console = rprime::cortex_m::console;

core::paper_controller g_ctrl;  // table in .bss

using probe::next_observation;
using probe::teacher;

}  // namespace

int main() {
  cortex_m::insn_counter counter;
  if (!counter.start()) {
    console::put("step_probe: SysTick does not count\n");
    return 2;
  }
  core::rng_stream world{2024u, 7u};
  constexpr std::uint32_t teach_steps = 2000;
  constexpr std::uint32_t learn_steps = 8000;
  for (std::uint32_t i = 0; i < teach_steps; ++i) {
    const observation o = next_observation(world);
    (void)g_ctrl.teach_step(o, teacher(o));
  }
  std::uint32_t min = 0xFFFFFFFFu;
  std::uint32_t max = 0;
  std::uint64_t sum = 0;
  for (std::uint32_t i = 0; i < learn_steps; ++i) {
    const observation o = next_observation(world);
    const std::uint32_t t0 = cortex_m::insn_counter::now();
    (void)g_ctrl.learn_step(o);
    const std::uint32_t t1 = cortex_m::insn_counter::now();
    const std::uint32_t n = counter.instructions(cortex_m::insn_counter::ticks(t0, t1));
    min = n < min ? n : min;
    max = n > max ? n : max;
    sum += n;
  }
  const auto mean = static_cast<std::uint32_t>((sum + learn_steps / 2) / learn_steps);
  console::put("step_probe: SysTick ticks per 1024 instructions ");
  console::put_u32(counter.ticks_per_1024());
  console::put("\nstep_probe: learn_step instructions min ");
  console::put_u32(min);
  console::put(" mean ");
  console::put_u32(mean);
  console::put(" max ");
  console::put_u32(max);
  console::put(" over ");
  console::put_u32(learn_steps);
  console::put(" steps\nstep_probe: worst case at 168 MHz, 1 instruction/cycle: ");
  console::put_u32(static_cast<std::uint32_t>((std::uint64_t{max} * 1000u + 84u) / 168u));
  console::put(" ns\nstep_probe: table crc ");
  console::put_hex(g_ctrl.table_crc());
  console::put(" updates ");
  console::put_u32(g_ctrl.counters().updates);
  console::put("\n");
  return (min > 0 && max < 1000000u) ? 0 : 1;
}
