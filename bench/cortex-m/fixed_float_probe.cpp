// Instructions per R' controller step on Cortex-M, fixed point against
// the same algorithm in float and double (bench/float_step.hpp), measured
// under QEMU `-icount` with rprime::cortex_m::insn_counter. On a
// soft-float part (M0) every float/double operation is a libgcc call
// (__aeabi_fadd, __aeabi_dmul, ...), and those instructions are counted.
//
// Four variants, each 2000 teacher steps and then 4000 timed learn_step()
// calls on the same deterministic observation stream (step_probe's):
//   fixed           paper_controller, telemetry::full (last() every step)
//   fixed-counters  telemetry::counters: the firmware's configuration
//   float, double   bench/float_step.hpp (which keeps no step record)
// Each prints one line:
//   fixed_float_probe: <variant> mean <n> min <n> max <n> steps <n> agree <n>
// where agree counts the learn steps whose action equals the first fixed
// run's, then one line
//   fixed_float_probe: telemetry modes bit-identical <yes|no>
// (the lean run's table CRC and ρ equal the full run's). telemetry::none
// is not built here: the probe fills 32 KB of flash with one more step. Exit status 0
// when every step was measured and the modes are bit-identical.
#include <cstdint>
#include <new>

#include "float_step.hpp"
#include "probe_run.hpp"

namespace rprime::probe_bench {

std::uint8_t g_fixed_actions[learn_steps / 4];
alignas(8) unsigned char g_turn[turn_bytes];

}  // namespace rprime::probe_bench

int main() {
  using namespace rprime;
  using namespace rprime::probe_bench;
  namespace console = rprime::cortex_m::console;
  using float_type = bench::float_controller<float>;
  using double_type = bench::float_controller<double>;
  static_assert(sizeof(float_type) <= turn_bytes && sizeof(double_type) <= turn_bytes, "g_turn too small");

  cortex_m::insn_counter counter;
  if (!counter.start()) {
    console::put("fixed_float_probe: SysTick does not count\n");
    return 2;
  }
  const fixed_result f = run_fixed_full(counter);
  if (!f.ok) return 3;
  const fixed_result fc = run_fixed_counters(counter);

  auto* const fl = new (g_turn) float_type{seed};
  const stats s = run("float", *fl, counter, false);
  fl->~float_type();
  auto* const db = new (g_turn) double_type{seed};
  const stats d = run("double", *db, counter, false);
  db->~double_type();

  const bool identical = fc.ok && fc.s.agree == learn_steps;
  console::put(identical ? "fixed_float_probe: telemetry modes bit-identical yes\n"
                         : "fixed_float_probe: telemetry modes bit-identical no\n");
  const bool measured = f.s.min > 0 && fc.s.min > 0 && s.min > 0 && d.min > 0 && d.max < 10000000u;
  return measured && identical ? 0 : 1;
}
