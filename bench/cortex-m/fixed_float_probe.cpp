// Instructions per R' controller step on Cortex-M, fixed point against
// the same algorithm in float and double (bench/float_step.hpp), measured
// under QEMU `-icount` with rprime::cortex_m::insn_counter. On a
// soft-float part (M0) every float/double operation is a libgcc call
// (__aeabi_fadd, __aeabi_dmul, ...), and those instructions are counted.
//
// Each variant runs 2000 teacher steps and then 4000 timed learn_step()
// calls on the same deterministic observation stream (step_probe's), and
// prints one line:
//   fixed_float_probe: <variant> mean <n> min <n> max <n> steps <n> agree <n>
// where agree counts the learn steps whose action equals the fixed-point
// controller's. Exit status 0 when every step was measured.
#include <cstdint>

#include "float_step.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/insn_counter.hpp"
#include "probe_scenario.hpp"

namespace {

using namespace rprime;
namespace console = rprime::cortex_m::console;

constexpr std::uint32_t seed = 2024;
constexpr std::uint32_t teach_steps = 2000;
constexpr std::uint32_t learn_steps = 4000;

core::paper_controller g_fixed;
bench::float_controller<float> g_float{seed};
bench::float_controller<double> g_double{seed};
std::uint8_t g_fixed_actions[learn_steps / 4];  // 2 bits per step (RAM budget: 8 KB)

action fixed_action(std::uint32_t i) { return static_cast<action>((g_fixed_actions[i / 4] >> (2 * (i % 4))) & 3u); }
void record_fixed_action(std::uint32_t i, action a) {
  g_fixed_actions[i / 4] = static_cast<std::uint8_t>(g_fixed_actions[i / 4] | (static_cast<unsigned>(a) << (2 * (i % 4))));
}

using probe::next_observation;
using probe::teacher;

struct stats {
  std::uint32_t min = 0xFFFFFFFFu;
  std::uint32_t max = 0;
  std::uint64_t sum = 0;
  std::uint32_t agree = 0;
};

template <class C>
stats run(const char* name, C& c, const cortex_m::insn_counter& counter, bool record) {
  core::rng_stream world{seed, 7u};
  for (std::uint32_t i = 0; i < teach_steps; ++i) {
    const observation o = next_observation(world);
    (void)c.teach_step(o, teacher(o));
  }
  stats s;
  for (std::uint32_t i = 0; i < learn_steps; ++i) {
    const observation o = next_observation(world);
    const std::uint32_t t0 = cortex_m::insn_counter::now();
    const action a = c.learn_step(o);
    const std::uint32_t t1 = cortex_m::insn_counter::now();
    const std::uint32_t n = counter.instructions(cortex_m::insn_counter::ticks(t0, t1));
    s.min = n < s.min ? n : s.min;
    s.max = n > s.max ? n : s.max;
    s.sum += n;
    if (record) record_fixed_action(i, a);
    s.agree += a == fixed_action(i) ? 1u : 0u;
  }
  console::put("fixed_float_probe: ");
  console::put(name);
  console::put(" mean ");
  console::put_u32(static_cast<std::uint32_t>((s.sum + learn_steps / 2) / learn_steps));
  console::put(" min ");
  console::put_u32(s.min);
  console::put(" max ");
  console::put_u32(s.max);
  console::put(" steps ");
  console::put_u32(learn_steps);
  console::put(" agree ");
  console::put_u32(s.agree);
  console::put("\n");
  return s;
}

}  // namespace

int main() {
  cortex_m::insn_counter counter;
  if (!counter.start()) {
    console::put("fixed_float_probe: SysTick does not count\n");
    return 2;
  }
  core::agent_config cfg{};
  cfg.seed = seed;
  if (g_fixed.configure(cfg) != status::ok) return 3;
  const stats f = run("fixed", g_fixed, counter, true);
  const stats s = run("float", g_float, counter, false);
  const stats d = run("double", g_double, counter, false);
  return (f.min > 0 && s.min > 0 && d.min > 0 && d.max < 10000000u) ? 0 : 1;
}
