// Instructions per controller step on the target, measured under QEMU
// `-icount` with SysTick (rprime::cortex_m::insn_counter). Runs the paper's
// 65-state R' controller for 2000 teacher steps and 8000 learning steps on
// a deterministic stream of observations and prints min/mean/max
// instructions of learn_step() (encode + reward + update + ε-greedy
// choice), the worst case at 168 MHz assuming one instruction per cycle,
// and the table's CRC-32; then the same run with telemetry::counters (the
// firmware's controller). Exit status 0 when every step was measured.
// targets/cortex-m/tests/check-step-budget turns the figures into a test.
#include <cstdint>

#include "rprime/core/controller.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/insn_counter.hpp"
#include "probe_scenario.hpp"

namespace {

using namespace rprime;
namespace console = rprime::cortex_m::console;

using probe::next_observation;
using probe::teacher;

core::paper_controller g_ctrl;  // table in .bss
core::controller<core::three_signal_encoder, core::telemetry::counters> g_lean;

struct step_stats {
  std::uint32_t min = 0xFFFFFFFFu;
  std::uint32_t max = 0;
  std::uint32_t mean = 0;
};

constexpr std::uint32_t teach_steps = 2000;
constexpr std::uint32_t learn_steps = 8000;

// 2000 teacher steps, then 8000 timed learning steps of `c`.
template <class Controller>
step_stats run(Controller& c, cortex_m::insn_counter& counter) {
  core::rng_stream world{2024u, 7u};
  for (std::uint32_t i = 0; i < teach_steps; ++i) {
    const core::observation o = next_observation(world);
    (void)c.teach_step(o, teacher(o));
  }
  step_stats st;
  std::uint64_t sum = 0;
  for (std::uint32_t i = 0; i < learn_steps; ++i) {
    const core::observation o = next_observation(world);
    const std::uint32_t t0 = cortex_m::insn_counter::now();
    (void)c.learn_step(o);
    const std::uint32_t t1 = cortex_m::insn_counter::now();
    const std::uint32_t n = counter.instructions(cortex_m::insn_counter::ticks(t0, t1));
    st.min = n < st.min ? n : st.min;
    st.max = n > st.max ? n : st.max;
    sum += n;
  }
  st.mean = static_cast<std::uint32_t>((sum + learn_steps / 2) / learn_steps);
  return st;
}

}  // namespace

int main() {
  cortex_m::insn_counter counter;
  if (!counter.start()) {
    console::put("step_probe: SysTick does not count\n");
    return 2;
  }
  const step_stats full = run(g_ctrl, counter);
  const step_stats lean = run(g_lean, counter);
  const std::uint32_t min = full.min;
  const std::uint32_t max = full.max;
  const std::uint32_t mean = full.mean;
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
  console::put("\nstep_probe: counters learn_step instructions min ");
  console::put_u32(lean.min);
  console::put(" mean ");
  console::put_u32(lean.mean);
  console::put(" max ");
  console::put_u32(lean.max);
  console::put(" table crc ");
  console::put_hex(g_lean.table_crc());
  console::put("\n");
  return (min > 0 && max < 1000000u && lean.min > 0 && lean.max < 1000000u) ? 0 : 1;
}
