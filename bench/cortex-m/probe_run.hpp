// fixed_float_probe's shared parts: the timed run over step_probe's
// observation stream, the fixed-point run's recorded actions, and the RAM
// the variants take turns in. Each fixed-point variant lives in its own
// translation unit (fixed_full.cpp, fixed_counters.cpp), as a firmware holds one
// controller type, so the compiler inlines the encoder into each
// learn_step exactly as it does for a single controller.
#pragma once

#include <cstddef>
#include <cstdint>

#include "probe_scenario.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/cortex_m/console.hpp"
#include "rprime/cortex_m/insn_counter.hpp"

namespace rprime::probe_bench {

inline constexpr std::uint32_t seed = 2024;
inline constexpr std::uint32_t teach_steps = 2000;
inline constexpr std::uint32_t learn_steps = 4000;

// Instructions per learn_step over the timed steps, and how many chose the
// same action as the first (full-telemetry fixed-point) run.
struct stats {
  std::uint32_t min = 0xFFFFFFFFu;
  std::uint32_t max = 0;
  std::uint64_t sum = 0;
  std::uint32_t agree = 0;
};

// The full-telemetry run's actions, 2 bits per step (defined in fixed_float_probe.cpp).
extern std::uint8_t g_fixed_actions[learn_steps / 4];
// Storage the variants after the first are constructed in, one at a time.
inline constexpr std::size_t turn_bytes = 2304;
extern unsigned char g_turn[turn_bytes];

inline core::action fixed_action(std::uint32_t i) {
  return static_cast<core::action>((g_fixed_actions[i / 4] >> (2 * (i % 4))) & 3u);
}
inline void record_fixed_action(std::uint32_t i, core::action a) {
  g_fixed_actions[i / 4] =
      static_cast<std::uint8_t>(g_fixed_actions[i / 4] | (static_cast<unsigned>(a) << (2 * (i % 4))));
}

// teach_steps teacher steps, then learn_steps timed learn_step() calls of
// `c`; records the actions when `record`, prints
//   fixed_float_probe: <name> mean <n> min <n> max <n> steps <n> agree <n>
template <class C>
stats run(const char* name, C& c, const cortex_m::insn_counter& counter, bool record) {
  namespace console = rprime::cortex_m::console;
  core::rng_stream world{seed, 7u};
  for (std::uint32_t i = 0; i < teach_steps; ++i) {
    const core::observation o = probe::next_observation(world);
    (void)c.teach_step(o, probe::teacher(o));
  }
  stats s;
  for (std::uint32_t i = 0; i < learn_steps; ++i) {
    const core::observation o = probe::next_observation(world);
    const std::uint32_t t0 = cortex_m::insn_counter::now();
    const core::action a = c.learn_step(o);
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

// The fixed-point variants (fixed_full.cpp, fixed_counters.cpp): the
// paper controller with that telemetry, default agent_config but the
// probe's seed. run_fixed_full records the actions, its table CRC and ρ;
// the lean run's ok says its table and ρ ended bit-identical to those
// (ok == false otherwise, or on a configure error).
struct fixed_result {
  stats s;
  bool ok = false;
};
fixed_result run_fixed_full(const cortex_m::insn_counter& counter);
fixed_result run_fixed_counters(const cortex_m::insn_counter& counter);

// The full run's table CRC and ρ (set by run_fixed_full).
extern std::uint32_t g_full_crc;
extern std::int64_t g_full_rho_raw;

}  // namespace rprime::probe_bench
