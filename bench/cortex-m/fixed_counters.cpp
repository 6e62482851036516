// fixed_float_probe's fixed-point run with telemetry::counters (see probe_run.hpp).
#include <new>

#include "probe_run.hpp"
#include "rprime/core/controller.hpp"

namespace rprime::probe_bench {

fixed_result run_fixed_counters(const cortex_m::insn_counter& counter) {
  using controller_type = core::controller<core::three_signal_encoder, core::telemetry::counters>;
  static_assert(sizeof(controller_type) <= turn_bytes && alignof(controller_type) <= 8, "g_turn too small");
  auto* const c = new (g_turn) controller_type;
  core::agent_config cfg{};
  cfg.seed = seed;
  fixed_result r;
  if (c->configure(cfg) == core::status::ok) {
    r.s = run("fixed-counters", *c, counter, false);
    r.ok = c->table_crc() == g_full_crc && c->rho_raw().raw == g_full_rho_raw;
  }
  c->~controller_type();
  return r;
}

}  // namespace rprime::probe_bench
